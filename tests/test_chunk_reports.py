"""A batch's report files are the report writers' text of each photo's orientation, byte for byte."""

import json

import numpy as np
import pytest

from resection.core import orient, read_gcps
from resection.core.batch import chunk_size, orient_batch, report_stem
from resection.core.orient import orient_many
from resection.core.products.html_report import render
from synthetic import write_odm_block


def test_the_batch_s_files_are_the_writers_text_of_each_photo(tmp_path):
    """The streamed JSON and HTML of every photo are ``OrientationResult.to_json`` and ``render`` of its
    orientation as its chunk made it (orient_many over the batch's chunks), byte for byte. The HTML is orient's
    own page byte for byte too; the JSON is orient's report but for the solvers' last digits (resect_many and
    resect do not round alike), so its position is compared to 1e-6 of the control's radius."""
    camera = write_odm_block(tmp_path / "gcp_list.txt", np.random.default_rng(3), 12)
    gcps = read_gcps(tmp_path / "gcp_list.txt")
    batch = orient_batch(gcps, camera, report_folder=tmp_path / "reports")
    assert len(batch.succeeded) == 12
    images, size = gcps.images, chunk_size(len(gcps.images))
    chunked = [orientation for start in range(0, len(images), size) for orientation in orient_many(
        [(gcps.for_image(image), camera, image) for image in images[start:start + size]], {"robust": True})]
    for image, orientation in zip(images, chunked):
        stem = tmp_path / "reports" / report_stem(image)
        json_text = stem.with_suffix(".json").read_text(encoding="utf-8")
        html_text = stem.with_suffix(".html").read_text(encoding="utf-8")
        assert json_text == orientation.to_json()
        assert html_text == render(orientation.to_dict())
        alone = orient(gcps, camera, image=image).to_dict()
        assert html_text == render(alone)
        streamed = json.loads(json_text)
        assert list(streamed) == list(alone) and streamed["warnings"] == alone["warnings"]
        xyz = gcps.for_image(image).map_xyz
        radius = float(np.sqrt(np.mean(np.sum((xyz - xyz.mean(axis=0)) ** 2, axis=1))))
        for key in ("x", "y", "z"):
            assert streamed["position"][key] == pytest.approx(alone["position"][key], abs=1e-6 * radius)
        assert [g["inlier"] for g in streamed["gcps"]] == [g["inlier"] for g in alone["gcps"]]
