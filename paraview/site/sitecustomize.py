"""Run at Python start-up by ParaView when scripts/paraview or scripts/pvpython put this folder on
PYTHONPATH: Debian 12's ParaView 5.11 imports inspect.getargspec (removed in Python 3.11) in
paraview.detail.pythonalgorithm, so no Python plugin loads without this. getfullargspec gives the
`.args` ParaView reads. Then runs the sitecustomize this one shadows (Debian's), if any."""
import importlib.machinery
import importlib.util
import inspect
import os
import sys

if not hasattr(inspect, "getargspec"):
    inspect.getargspec = inspect.getfullargspec

_here = os.path.dirname(os.path.abspath(__file__))
_rest = [p for p in sys.path if os.path.abspath(p or ".") != _here]
_spec = importlib.machinery.PathFinder.find_spec("sitecustomize", _rest)
if _spec is not None and _spec.loader is not None:
    _module = importlib.util.module_from_spec(_spec)
    try:
        _spec.loader.exec_module(_module)
    except Exception:  # the shadowed one's own failure is not ours to raise at start-up
        pass
