"""What a photo's report costs to write as text: ``to_json`` and the HTML page (``render``) of the archive
benchmark's photos, CPU time per report.

    bench/.venv/bin/python bench/bench_reports.py [--photos 200] [--repeats 5]

The photos are those of ``bench_archive.py`` (20 GCPs each in UTM 33N, robust), oriented once by
``orient_many``; each text is then made ``--repeats`` times over all the reports, and the least and the
median CPU time per report printed, with a digest of the texts (the same digest before and after a change
means the same bytes). Run it with an older tree first on ``PYTHONPATH`` for the before.
"""

import argparse
import hashlib
import os
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--photos", type=int, default=200)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    import bench_archive

    from resection.core import read_gcps
    from resection.core.io.json_text import to_json
    from resection.core.orient import orient_many
    from resection.core.products.html_report import load_templates, render

    with tempfile.TemporaryDirectory(prefix="bench_reports.") as work:
        gcp_file = os.path.join(work, "gcp_list.txt")
        bench_archive.make_block(gcp_file, args.photos)
        gcps = read_gcps(gcp_file)
    camera = bench_archive._camera()
    reports = [orientation.to_dict() for orientation in orient_many(
        [(gcps.for_image(image), camera, image) for image in gcps.images], {"robust": True})]
    templates = load_templates()
    digest = hashlib.sha256()
    for report in reports:
        digest.update(to_json(report).encode() + render(report, templates).encode())
    print(f"{len(reports)} reports, texts' digest {digest.hexdigest()[:16]}")
    for name, write in (("JSON (to_json)", to_json), ("HTML (render)", lambda report: render(report, templates))):
        times = []
        for _ in range(args.repeats):
            start = time.process_time()
            for report in reports:
                write(report)
            times.append(1e3 * (time.process_time() - start) / len(reports))
        times.sort()
        print(f"{name}: {times[0]:.3f} ms a report at the least, {times[len(times) // 2]:.3f} the median")


if __name__ == "__main__":
    main()
