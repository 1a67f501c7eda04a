# Runs one unittest module (TRACER_TEST_MODULE) inside freecadcmd; exits non-zero on failure.
import importlib.util
import os
import sys
import unittest

path = os.environ["TRACER_TEST_MODULE"]
sys.path.insert(0, os.path.dirname(path))
spec = importlib.util.spec_from_file_location(os.path.splitext(os.path.basename(path))[0], path)
module = importlib.util.module_from_spec(spec)
spec.loader.exec_module(module)
suite = unittest.defaultTestLoader.loadTestsFromModule(module)
result = unittest.TextTestRunner(verbosity=2, stream=sys.stdout).run(suite)
passed = result.testsRun - len(result.failures) - len(result.errors) - len(result.skipped)
print(f"{passed} passed, {len(result.failures) + len(result.errors)} failed, {len(result.skipped)} skipped")
sys.exit(0 if result.wasSuccessful() else 1)
