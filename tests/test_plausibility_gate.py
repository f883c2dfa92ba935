"""The diagnoses of a poor fit (a mirrored re-solve, a focal-length search) run only for a misfit that noise
cannot explain; a fit failing the 5 % global test at the true noise keeps its warning without them."""

import importlib

import numpy as np
import pytest
from scipy.stats import chi2

from resection.core import ImplausiblePoseError, resect
from resection.core.solver import plausibility
from resection.core.solver.many import resect_many
from synthetic import aerial_scene

MISFIT_WARNING = "The residuals do not fit the a-priori pixel sigma"


def _noise_only_failure():
    """20 GCPs with 1 px noise, stated as 1 px: seed 19 is one of the fits that fail the 5 % test by chance."""
    rng = np.random.default_rng(19)
    camera, _, _, xyz, pixels, _ = aerial_scene(rng, n=20, noise_px=1.0)
    return camera, xyz, pixels


@pytest.fixture
def diagnoses(monkeypatch):
    """The diagnoses' calls, recorded (they still run)."""
    calls = []
    for name in ("mirrored_fit", "focal_estimate"):
        original = getattr(plausibility, name)

        def recorded(*args, _name=name, _original=original, **kwargs):
            calls.append(_name)
            return _original(*args, **kwargs)

        monkeypatch.setattr(plausibility, name, recorded)
    return calls


def test_the_gate_is_the_global_test_at_one_in_a_million():
    camera, xyz, pixels = _noise_only_failure()
    result = resect(xyz, pixels, camera, robust=True)
    assert result.dof == 34
    gate = chi2.isf(plausibility.DIAGNOSIS_ALPHA, 34) / 34
    assert result.global_bounds[1] < result.variance_factor < gate
    assert not plausibility.worth_diagnosing(result)
    result.variance_factor = 10.0 * gate  # a misfit spread over every GCP
    assert plausibility.worth_diagnosing(result)


def test_a_noise_only_failure_is_not_diagnosed_and_keeps_its_warning(diagnoses):
    camera, xyz, pixels = _noise_only_failure()
    result = resect(xyz, pixels, camera, robust=True)
    assert plausibility.suspicious(result) and not plausibility.worth_diagnosing(result)
    assert result.global_test_passed is False and result.covariance_basis == "a posteriori"
    assert result.warnings and result.warnings[0].startswith(MISFIT_WARNING)
    assert diagnoses == []
    # resect_many keeps the photo in its arrays and gives the same answer, warning included.
    stats = {}
    batched = resect_many([xyz], [pixels], camera, robust=True, stats=stats)[0]
    assert stats["arrays"] == 1 and stats["resect"] == 0
    assert batched.warnings == result.warnings
    assert np.max(np.abs(batched.position - result.position)) <= 1e-6 * 1000.0


def test_a_misfit_beyond_the_gate_is_diagnosed_and_without_a_cause_keeps_its_pose_and_warning(diagnoses):
    rng = np.random.default_rng(19)
    camera, _, _, xyz, pixels, _ = aerial_scene(rng, n=20, noise_px=4.0)  # four times the stated 1 px
    result = resect(xyz, pixels, camera, robust=False)
    assert plausibility.worth_diagnosing(result)
    assert diagnoses == ["mirrored_fit", "focal_estimate"]
    assert result.warnings[0].startswith(MISFIT_WARNING)
    stats = {}
    batched = resect_many([xyz], [pixels], camera, robust=False, stats=stats)[0]
    assert stats["resect reasons"] == {"a fit far beyond the noise (resect tries other models)": 1}
    assert batched.warnings == result.warnings


def test_a_misfit_carried_by_one_gcp_is_not_diagnosed(diagnoses):
    """Without robust estimation one 150 px blunder fails the global test far beyond the noise, but the other
    GCPs fit the camera at the noise: no other model of the photo can be the cause."""
    rng = np.random.default_rng(19)
    camera, _, _, xyz, pixels, _ = aerial_scene(rng, n=20, noise_px=1.0)
    pixels[6] += (150.0, -40.0)
    result = resect(xyz, pixels, camera, robust=False)
    assert result.variance_factor > 10 * chi2.isf(plausibility.DIAGNOSIS_ALPHA, 34) / 34
    assert not plausibility.worth_diagnosing(result)
    assert diagnoses == []
    assert result.warnings[0].startswith(MISFIT_WARNING)
    assert result.decisions[6] == "suspect" and result.decisions.count("suspect") == 1
    # The same GCPs with the rows counted from the bottom: every GCP misfits, and the diagnoses run.
    mirrored = np.column_stack([pixels[:, 0], camera.height - pixels[:, 1]])
    with pytest.raises(ImplausiblePoseError):
        resect(xyz, mirrored, camera, robust=False)
    assert diagnoses[:2] == ["mirrored_fit", "focal_estimate"]


def test_orient_tries_the_swapped_axis_order_only_beyond_the_gate(monkeypatch):
    """orient's own diagnosis (the GCPs' x and y exchanged, a second resect) is gated as resect's are: a fit
    failing the 5 % test by chance is solved once and keeps its warning."""
    from resection.core import GcpSet, GroundControlPoint, orient
    orient_module = importlib.import_module("resection.core.orient")

    camera, xyz, pixels = _noise_only_failure()
    # The scene on a UTM 33N grid (metres near the central meridian, where grid and ground agree to 4e-4).
    points = [GroundControlPoint(str(i + 1), 500000.0 + x, 5000000.0 + y, z, col, row, "photo.jpg")
              for i, ((x, y, z), (col, row)) in enumerate(zip(xyz, pixels))]
    gcps = GcpSet(points, "EPSG:32633", source="gcps.csv")
    solves = []
    original = orient_module.resect

    def recorded(*args, **kwargs):
        solves.append(1)
        return original(*args, **kwargs)

    monkeypatch.setattr(orient_module, "resect", recorded)
    result = orient(gcps, camera, image="photo.jpg", robust=True)
    assert plausibility.suspicious(result.resection)  # fails the 5 % test
    assert not plausibility.worth_diagnosing(result.resection)
    assert len(solves) == 1
    assert any(w.startswith(MISFIT_WARNING) for w in result.warnings)


@pytest.mark.parametrize("n, robust", [(5, False), (6, False), (5, True), (8, True)])
def test_with_few_gcps_the_gate_refuses_every_mirrored_photo_the_diagnoses_would(n, robust, monkeypatch):
    """With few GCPs the others can fit a mirrored photo at the noise once its worst GCP is left out: the gate
    must not take that GCP as the misfit's carrier there, so every mirrored photo the ungated diagnoses
    refuse as mirrored is refused as mirrored with the gate too."""

    def causes():
        found = []
        for seed in range(20):
            rng = np.random.default_rng(seed)
            camera, _, _, xyz, pixels, _ = aerial_scene(rng, n=n, noise_px=1.0)
            mirrored = np.column_stack([pixels[:, 0], 2 * camera.cy - pixels[:, 1]])
            try:
                resect(xyz, mirrored, camera, robust=robust)
                found.append(None)
            except ImplausiblePoseError as refusal:
                found.append(refusal.cause)
        return found

    gated = causes()
    monkeypatch.setattr(plausibility, "worth_diagnosing", plausibility.suspicious)
    ungated = causes()
    assert gated == ungated
    assert gated.count("mirrored") >= 15
