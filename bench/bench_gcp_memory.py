"""Bytes a GCP list holds per row once read, and the reading's peak, on a list of ODM rows.

    python bench/bench_gcp_memory.py [--rows 2000000] [--per-photo 20]

The list (``bench_huge_gcp_list.write_list``: photos of ``per-photo`` GCPs, named ids) is read in a fresh
process under tracemalloc: ``held`` is what the ``GcpSet`` keeps after the reading (traced memory still
allocated, less that before it), ``peak`` the most the reading allocated at once; both per row. Then the
photos are grouped (``images``, the index ``for_image`` uses) and that is counted too. The peak resident
memory (ru_maxrss) of the process is given beside it.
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
import json, resource, sys, tracemalloc
from resection.core import read_gcps
path = sys.argv[1]
tracemalloc.start()
before = tracemalloc.get_traced_memory()[0]
gcps = read_gcps(path)
held, peak = tracemalloc.get_traced_memory()
photos = len(gcps.images)
indexed = tracemalloc.get_traced_memory()[0]
tracemalloc.stop()
rows = len(gcps)
print(json.dumps({"rows": rows, "photos": photos, "held_b": (held - before) / rows, "peak_b": (peak - before) / rows,
                  "indexed_b": (indexed - before) / rows,
                  "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
"""


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rows", type=int, default=2_000_000)
    parser.add_argument("--per-photo", type=int, default=20)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "gcp_list.txt"
        write_list(path, args.rows, args.per_photo)
        done = subprocess.run([sys.executable, "-c", STAGE, str(path)], capture_output=True, text=True, check=True)
    found = json.loads(done.stdout)
    print(f"{found['rows']} rows in {found['photos']} photos: held {found['held_b']:.0f} B a row after reading, "
          f"{found['indexed_b']:.0f} B a row with the photos grouped; reading's peak {found['peak_b']:.0f} B a row; "
          f"peak RSS {found['peak_rss_mb']:.0f} MB")


if __name__ == "__main__":
    main()
