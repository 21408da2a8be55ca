"""The bench's Python modules (bench/*.py) for the tests, loaded from their files: bench/ is
not a package, and run_bench imports its siblings (runner, beds, scaling, report, …) by name."""
import importlib.util
import os
import sys

REPO = os.environ.get("RHIZODEM_SOURCE_DIR") or os.path.abspath(
    os.path.join(os.path.dirname(__file__), "..", ".."))
BENCH = os.path.join(REPO, "bench")


def load(name):
    """bench/<name>.py as a module."""
    if BENCH not in sys.path:
        sys.path.insert(0, BENCH)  # run_bench's own imports
    spec = importlib.util.spec_from_file_location(name, os.path.join(BENCH, name + ".py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
