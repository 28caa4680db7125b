"""Python's quatasc.assembly.run(out_dir=...) writes replay.html beside log.csv, holding the
run's log (no error), as `quatasc-bench run` does.  Usage: python_run_page.py OUT_DIR"""
import base64
import json
import pathlib
import re
import shutil
import struct
import sys

import quatasc

out = pathlib.Path(sys.argv[1])
shutil.rmtree(out, ignore_errors=True)
result = quatasc.assembly.run(out_dir=str(out), write_plots=False, max_time=2.0)
page = (out / "replay.html").read_text()
data = json.loads(re.search(r'<script type="application/json" id="quatasc-replay-data">(.*?)</script>', page,
                            re.S).group(1))
assert data["error"] is None, data["error"]
assert len(data["runs"]) == 1
log = data["runs"][0]["log"]
assert log["rows"] == result.summary["samples"], (log["rows"], result.summary["samples"])
# The page's time column is the log's, bit for bit (base64 of little-endian doubles).
t = struct.unpack(f"<{log['rows']}d", base64.b64decode(log["columns"]["t"]))
csv_rows = (out / "log.csv").read_text().strip().split("\n")
logged = [float(row.split(",")[csv_rows[0].split(",").index("t")]) for row in csv_rows[1:]]
assert list(t) == logged, "the page's t is not the log's"
log_rows = csv_rows[1:]
scene = json.loads((out / "replay_scene.json").read_text())
assert scene["robot"]["joints"] == [f"joint_{j}" for j in range(1, 7)]
print(f"{out}/replay.html: {len(log_rows)} samples, {len(page) / 1e6:.2f} MB")
