"""The textbook ports, installed as d3d9emu.samples: each module's main(argv) runs it headless
(``d3d9emu list`` names them, ``d3d9emu run NAME`` runs one). In the checkout this is the
samples/ folder, whose files also run as scripts (python samples/point_light.py)."""
import ast
import importlib.util
import os

HERE = os.path.dirname(os.path.abspath(__file__))


def names():
    """The samples' module names, sorted."""
    return sorted(f[:-3] for f in os.listdir(HERE) if f.endswith(".py") and not f.startswith("_"))


def load(name):
    """A fresh module of sample ``name`` (its globals as at the start of a run); call its
    main(argv). Raises ValueError for a name that is not a sample."""
    if name not in names():
        raise ValueError("no sample %r; the samples are %s" % (name, ", ".join(names())))
    spec = importlib.util.spec_from_file_location("d3d9emu.samples." + name, os.path.join(HERE, name + ".py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def summary(name):
    """The first sentence of a sample's docstring, without importing it."""
    with open(os.path.join(HERE, name + ".py"), encoding="utf-8") as f:
        doc = ast.get_docstring(ast.parse(f.read())) or ""
    text = " ".join(doc.split())
    end = text.find("), ")
    return text[:end + 1] if end >= 0 else text.split(". ")[0]
