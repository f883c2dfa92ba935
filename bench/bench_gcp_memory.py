"""Bytes a GCP list holds per row once read, and the reading's peak, on lists of ODM rows whose ids repeat
from photo to photo and whose ids are all distinct.

    python bench/bench_gcp_memory.py [--rows 2000000] [--per-photo 20] [--ids repeated distinct]

The list (``bench_huge_gcp_list.write_list``: photos of ``per-photo`` GCPs; ids ``g0``, ``g1``, ... in every
photo, or, with distinct ids, ``g<photo>_<k>`` as in ``bench_archive.py``) is read in a fresh process under
tracemalloc: ``held`` is what the ``GcpSet`` keeps after the reading (traced memory still allocated, less
that before it), ``peak`` the most the reading allocated at once; both per row. Then the photos are grouped
(``images``, the index ``for_image`` uses) and that is counted too. The peak resident memory (ru_maxrss) of
the process is given beside it.
"""

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_huge_gcp_list import write_list  # noqa: E402

STAGE = """
import json, resource, sys, time, tracemalloc
from resection.core import read_gcps
path = sys.argv[1]
tracemalloc.start()
before = tracemalloc.get_traced_memory()[0]
started = time.process_time()
gcps = read_gcps(path)
seconds = time.process_time() - started
held, peak = tracemalloc.get_traced_memory()
photos = len(gcps.images)
indexed = tracemalloc.get_traced_memory()[0]
tracemalloc.stop()
rows = len(gcps)
print(json.dumps({"rows": rows, "photos": photos, "distinct_ids": len(gcps.id_names), "held_b": (held - before) / rows,
                  "peak_b": (peak - before) / rows, "indexed_b": (indexed - before) / rows, "cpu_s": seconds,
                  "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
"""


def distinct_ids(path):
    """Rename each row's id ``g<k>`` to ``g<photo>_<k>`` (the photo's number), as bench_archive's lists have."""
    renamed = path.with_name("distinct_" + path.name)
    with open(path, encoding="utf-8") as source, open(renamed, "w", encoding="utf-8") as target:
        target.write(next(source))
        for line in source:
            head, photo, gcp_id = line.rsplit(" ", 2)
            target.write(f"{head} {photo} g{int(photo[4:10])}_{gcp_id[1:]}")
    return renamed


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rows", type=int, default=2_000_000)
    parser.add_argument("--per-photo", type=int, default=20)
    parser.add_argument("--ids", nargs="+", choices=("repeated", "distinct"), default=["repeated", "distinct"])
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "gcp_list.txt"
        write_list(path, args.rows, args.per_photo)
        for kind in args.ids:
            listed = path if kind == "repeated" else distinct_ids(path)
            done = subprocess.run([sys.executable, "-c", STAGE, str(listed)], capture_output=True, text=True,
                                  check=True)
            found = json.loads(done.stdout)
            print(f"{kind} ids: {found['rows']} rows in {found['photos']} photos, {found['distinct_ids']} distinct ids: "
                  f"held {found['held_b']:.0f} B a row after reading, {found['indexed_b']:.0f} B a row with the "
                  f"photos grouped; reading's peak {found['peak_b']:.0f} B a row; peak RSS "
                  f"{found['peak_rss_mb']:.0f} MB; reading {found['cpu_s']:.1f} s CPU (under tracemalloc)")


if __name__ == "__main__":
    main()
