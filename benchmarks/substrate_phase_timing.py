"""End-to-end time of ``sulcasym phase-diagram --out FILE.png`` (25 ratios, half-space), as a
ratio to ``sulcasym thresholds --support sliding --L 2`` (start-up and imports) in one run.

Run: ``python benchmarks/substrate_phase_timing.py``. Wall and CPU (children's user + sys)
seconds are printed; on a loaded machine compare CPU, the wall time is the idle-core estimate.
"""

import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

EXE = str(Path(sys.executable).with_name("sulcasym"))


def timed(argv):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    subprocess.run([EXE, *argv], check=True, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


if __name__ == "__main__":
    with tempfile.TemporaryDirectory() as d:
        ref = timed(["thresholds", "--support", "sliding", "--L", "2"])
        pd = timed(["phase-diagram", "--out", os.path.join(d, "pd.png")])
    print(f"thresholds (start-up reference): wall {ref[0]:.2f} s, cpu {ref[1]:.2f} s")
    print(f"phase-diagram --out: wall {pd[0]:.2f} s, cpu {pd[1]:.2f} s; ratio to the "
          f"reference {pd[1] / ref[1]:.1f} (cpu)")
    print(f"load average: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
