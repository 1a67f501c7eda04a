# Runs a Python file inside freecadcmd and exits with its status. freecadcmd itself exits 0
# even when the script raises, so scripts and tests are run through this file:
#     TRACER_RUN=path/to/script.py freecadcmd scripts/fcrun.py
import os
import runpy
import sys
import traceback

status = 0
try:
    runpy.run_path(os.environ["TRACER_RUN"], run_name="__main__")
except SystemExit as e:
    status = e.code if isinstance(e.code, int) else (0 if e.code is None else 1)
except BaseException:
    traceback.print_exc()
    status = 1
sys.stdout.flush()
sys.stderr.flush()
os._exit(status)
