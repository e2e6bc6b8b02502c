"""The defaults a ParaView user really gets: every property of every UrbanMesh filter, created in
pvpython on an input that has IsFeature as its active scalars (the output of Structure Tensor
Features, updated first, as the GUI does before the next filter is applied), and on one whose
active scalars are another array, must equal the VTK class default (read through the wrapped
class) and the default of the filter's page in Documentation/. The LAS reader and the glb writer
are compared with their classes too (their pages have no per-property table of this form).

Array-list domains fill a property from the input's arrays when the proxy is made; that is how
Locked Array became IsFeature (every feature vertex locked). No property may differ from the
class, except the ones listed in INTENDED below, each with its reason."""
import argparse
import math
import os
import re
import sys

from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm

parser = argparse.ArgumentParser()
parser.add_argument("--plugin", required=True)
parser.add_argument("--docs", required=True, help="the Documentation/ folder")
args = parser.parse_args()
LoadPlugin(args.plugin, remote=False, ns=globals())
import urbanmesh  # noqa: E402  (the wrapped classes, on PYTHONPATH)
from vtkmodules.vtkCommonDataModel import vtkDataObject  # noqa: E402

failures = []


def fail(what):
    print("FAILED:", what)
    failures.append(what)


# Differences that are meant, with why. Key: (proxy, XML property name).
NONE_NAMES = (None, "", "(none)")
INTENDED = {
    # ParaView's array list offers "(none)" for no array; the class treats "(none)" like its
    # nullptr default (see vtkFeaturePreservingDecimate::RequestData). Compared as "no array".
    ("FeaturePreservingDecimate", "LockedArrayName"): "none-equivalent",
    ("FeaturePreservingLODChain", "LockedArrayName"): "none-equivalent",
    # An empty string property of the XML against the class's nullptr: both mean "not given"
    # (every class; no colours; the file comes from the dialog; no folder).
    ("UrbanMeshLASReader", "Classes"): "none-equivalent",
    ("UrbanMeshLASReader", "FileName"): "none-equivalent",
    ("UrbanMeshGLTFWriter", "ColorArrayName"): "none-equivalent",
    ("UrbanMeshGLTFWriter", "FileName"): "none-equivalent",
    ("UrbanMeshTiledPipeline", "InputFileName"): "none-equivalent",
    ("UrbanMeshTiledPipeline", "OutputFileName"): "none-equivalent",
    ("UrbanMeshTiledPipeline", "TileDirectory"): "none-equivalent",
    ("UrbanMeshTiledPipeline", "ScratchDirectory"): "none-equivalent",
}
# The page documenting a proxy, when it is not Documentation/<proxy>.md: the LOD chain is a
# section of the decimator's page (it has every decimator property plus its own table).
# None: no parameter table to compare (LASReader.md pairs UseBounds and Bounds in one row;
# WebExport.md documents the CLI's options).
DOC_PAGE = {"FeaturePreservingLODChain": "FeaturePreservingDecimate",
            "UrbanMeshLASReader": None, "UrbanMeshGLTFWriter": None,
            "UrbanMeshTiledPipeline": "TiledPipeline"}


def same_number(a, b):
    a, b = float(a), float(b)
    return a == b or (math.isfinite(a) and abs(a - b) <= 1e-12 * max(abs(a), abs(b)))


def proxy_values(prop):
    return [prop.GetElement(i) for i in range(prop.GetNumberOfElements())]


def class_values(obj, prop):
    """The class default behind an XML property, read with the getter of its set command."""
    command = prop.GetCommand()
    if command == "SetInputArrayToProcess":
        info = obj.GetInputArrayInformation(0)
        name = info.Get(vtkDataObject.FIELD_NAME()) if info.Has(vtkDataObject.FIELD_NAME()) else None
        assoc = info.Get(vtkDataObject.FIELD_ASSOCIATION())
        return ["0", "0", "0", str(assoc), name]
    getter = "Get" + command[3:]
    if prop.GetRepeatCommand():  # SetScale(i, s) with SetNumberOfScales(n)
        count = getattr(obj, prop.GetSetNumberCommand().replace("Set", "Get", 1))()
        return [getattr(obj, getter)(i) for i in range(count)]
    value = getattr(obj, getter)()
    return list(value) if isinstance(value, (tuple, list)) else [value]


def pv_name(prop):
    return re.sub(r"[^0-9A-Za-z_]", "", prop.GetXMLLabel() or "")


def doc_defaults(page):
    """pvpython name -> default cell of the parameter table of a filter's page."""
    table = {}
    with open(os.path.join(args.docs, page + ".md")) as f:
        header = None
        for line in f:
            if not line.startswith("|"):
                header = None
                continue
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if header is None:
                header = [c.lower() for c in cells]
                continue
            if "pvpython" not in header or "default" not in header or set(line) <= set("|-: \n"):
                continue
            names = re.findall(r"`([A-Za-z]\w*)", cells[header.index("pvpython")])
            if names:
                table[names[0]] = cells[header.index("default")]
    return table


def parse_doc_default(cell):
    """A default cell as values: "0.9 (keep 10%)", "on", "Additive (1)", "`IsFeature`",
    "1.0, 1.5, 2.0", "0 0 0", "empty / `(none)`"."""
    text = cell.replace("\\|", "|")
    if re.match(r"^(empty|none|\(none\))", text.strip("` "), re.I):
        return [None]
    m = re.match(r"^\s*(-?[0-9.]+(?:e-?[0-9]+)?(?:[ ,]+-?[0-9.]+(?:e-?[0-9]+)?)*)(?![\w.])", text)
    if m:
        return [float(v) for v in re.split(r"[ ,]+", m.group(1).strip())]
    if re.match(r"^on\b", text, re.I):
        return [1.0]
    if re.match(r"^off\b", text, re.I):
        return [0.0]
    m = re.match(r"^[A-Za-z][\w -]*\((-?[0-9]+)\)", text)
    if m:
        return [float(m.group(1))]
    m = re.match(r"^`([^`]+)`", text)
    if m:
        return [m.group(1)]
    return None


def equal(pxy, key, got, want):
    if INTENDED.get((pxy, key)) == "none-equivalent":
        return all(g in NONE_NAMES for g in got) and all(w in NONE_NAMES for w in want)
    if len(got) != len(want):
        return False
    for g, w in zip(got, want):
        if w is None or isinstance(w, str) or isinstance(g, str) and not _is_number(g):
            if str(g) != str(w):
                return False
        elif not same_number(g, w):
            return False
    return True


def _is_number(s):
    try:
        float(s)
        return True
    except (TypeError, ValueError):
        return False


def check_proxy(pxy, what):
    name = pxy.GetXMLName()
    obj = getattr(urbanmesh, pxy.SMProxy.GetVTKClassName())()
    page = DOC_PAGE.get(name, name)
    docs = doc_defaults(page) if page else None
    it = pxy.SMProxy.NewPropertyIterator()
    it.Begin()
    checked = 0
    while not it.IsAtEnd():
        key, prop = it.GetKey(), it.GetProperty()
        it.Next()
        if prop.GetInformationOnly() or prop.IsA("vtkSMInputProperty") or not prop.GetCommand():
            continue
        got = proxy_values(prop)
        try:
            want = class_values(obj, prop)
        except AttributeError as e:
            fail("%s.%s: no getter for %s (%s)" % (name, key, prop.GetCommand(), e))
            continue
        checked += 1
        if not equal(name, key, got, want):
            fail("%s %s.%s: proxy %r, VTK class %r" % (what, name, key, got, want))
        if docs is None:
            continue
        label = pv_name(prop)
        if label not in docs:
            fail("%s.%s (%s) has no row in Documentation/%s.md" % (name, key, label,
                                                                  DOC_PAGE.get(name, name)))
            continue
        documented = parse_doc_default(docs[label])
        if documented is None:
            fail("%s.%s: cannot read the documented default %r" % (name, key, docs[label]))
            continue
        if key == "FeatureMask":  # the table gives the array name only
            got = got[4:]
        if not equal(name, key, got, documented):
            fail("%s %s.%s: proxy %r, Documentation/%s.md %r" % (what, name, key, got,
                                                                  DOC_PAGE.get(name, name),
                                                                  docs[label]))
    return checked


# Input 1: IsFeature as the active point scalars (the real features filter, updated).
sphere = Sphere(ThetaResolution=24, PhiResolution=24)
features = StructureTensorFeatures(Input=sphere)
features.UpdatePipeline()
info = features.GetDataInformation().GetPointDataInformation()
active = [info.GetArrayInformation(i).GetName() for i in range(info.GetNumberOfArrays())
          if info.IsArrayAnAttribute(i) == 0]
if active != ["IsFeature"]:
    fail("the features output has IsFeature as active scalars (has %r)" % active)
# Input 2: another array as the active scalars, no IsFeature.
other = Calculator(Input=sphere, ResultArrayName="Other", Function="coordsX+2")
other.UpdatePipeline()

count = 0
for what, source in (("on IsFeature scalars:", features), ("on other scalars:", other)):
    count += check_proxy(PoissonSurface(Input=source), what)
    count += check_proxy(StructureTensorFeatures(Input=source), what)
    count += check_proxy(FeaturePreservingDecimate(Input=source), what)
    count += check_proxy(FeaturePreservingLODChain(Input=source), what)
    count += check_proxy(HausdorffCompare(Reference=source, Compared=source), what)
# The reader and the writer, by their XML names (paraview.simple names them by label).
for group, xml_name in (("sources", "UrbanMeshLASReader"), ("writers", "UrbanMeshGLTFWriter")):
    count += check_proxy(sm._getPyProxy(sm.CreateProxy(group, xml_name)), group + ":")
# The tiled pipeline is a source (file in): its defaults do not depend on an input.
count += check_proxy(TiledPipeline(), "source:")
print("%d property defaults compared" % count)
if failures:
    print("%d failed" % len(failures))
    sys.exit(1)
print("PASSED")
