#!/usr/bin/env python3
"""Cross-checks upanel's run-directory files against VTK's own XML reader.

VTK (Debian's python3-vtk9, importable by Debian's /usr/bin/python3) is the reader ParaView
uses, so it is the judge of whether our .vtp files are right:

  1. runs `vtk_fixture_writer write WORKDIR` (our writer; it also writes expected.json, the
     exact values),
  2. reads snapshots.pvd (VTK's Python modules have no vtkPVDReader, which is ParaView's, so
     the collection is parsed with xml.etree the way ParaView reads it) and every .vtp it
     lists with vtkXMLPolyDataReader, and compares counts, connectivity, every array (type,
     components, exact values), the active scalars and the FieldData step/time/string arrays,
  3. checks manifest.json is strict JSON (no NaN) and loads.csv holds the exact values,
  4. has VTK write the same snapshot (binary with UInt32 and UInt64 headers, and ascii) and
     checks that upanel's read_vtp (`vtk_fixture_writer dump`) reads it exactly,
  5. negative controls: a truncated file must make VTK report an error, and a one-ulp
     difference must be reported as a mismatch, so the checks above cannot pass vacuously.

VTK reads a damaged inline array without complaint (it just returns garbage), which is why
every value is compared, not only whether VTK reported errors.

Usage: vtk_read_check.py --writer PATH/TO/vtk_fixture_writer --workdir DIR
Exit status 0 when everything agrees, 1 otherwise (each difference is printed).
"""

import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

try:
    from vtkmodules.vtkCommonCore import (vtkDoubleArray, vtkIntArray, vtkLogger, vtkOutputWindow, vtkPoints,
                                          vtkStringArray, vtkStringOutputWindow, vtkVersion)
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader, vtkXMLPolyDataWriter
except ImportError as error:  # pragma: no cover - environment problem, reported plainly
    sys.stderr.write(
        "vtk_read_check: cannot import VTK's Python modules with %s (%s).\n"
        "Install Debian's python3-vtk9 (apt-get install -y python3-vtk9) and use /usr/bin/python3,\n"
        "or configure with -DUPANEL_VTK_PYTHON=<python that can import vtkmodules>.\n" % (sys.executable, error))
    sys.exit(1)

CELL_ARRAYS = [("kind", "int", 1), ("body_id", "int", 1), ("component_id", "int", 1), ("mu", "double", 1),
               ("sigma", "double", 1), ("cp", "double", 1), ("velocity", "double", 3)]


class Checker:
    """Collects differences instead of stopping at the first, and counts what was compared."""

    def __init__(self):
        self.problems = []
        self.values = 0

    def same(self, where, expected, actual):
        self.values += 1
        if not same_value(expected, actual):
            self.problems.append("%s: expected %r, actual %r (exact equality required)" % (where, expected, actual))
            return False
        return True

    def require(self, condition, message):
        if not condition:
            self.problems.append(message)
        return condition


def same_value(expected, actual):
    if isinstance(expected, float) or isinstance(actual, float):
        if math.isnan(expected) and math.isnan(actual):
            return True
        return float(expected) == float(actual)
    return expected == actual


def read_with_vtk(path):
    """Returns (polydata, error text). Errors and warnings of the reader and the XML parser
    go to VTK's output window; a string window collects them."""
    window = vtkStringOutputWindow()
    vtkOutputWindow.SetInstance(window)
    events = []
    reader = vtkXMLPolyDataReader()
    reader.AddObserver("ErrorEvent", lambda obj, event: events.append(event))
    reader.AddObserver("WarningEvent", lambda obj, event: events.append(event))
    if not reader.CanReadFile(path):
        return None, "vtkXMLPolyDataReader.CanReadFile says it cannot read this file"
    reader.SetFileName(path)
    reader.Update()
    text = window.GetOutput().strip()
    if events or text:
        return None, (text or ", ".join(events))
    return reader.GetOutput(), ""


def compare_polydata(check, name, poly, expected):
    points, cells = expected["points"], expected["cells"]
    if not check.require(poly.GetNumberOfPoints() == len(points),
                         "%s: %d points, expected %d" % (name, poly.GetNumberOfPoints(), len(points))):
        return
    if not check.require(poly.GetNumberOfCells() == len(cells) and poly.GetNumberOfPolys() == len(cells),
                         "%s: %d cells (%d polys), expected %d" %
                         (name, poly.GetNumberOfCells(), poly.GetNumberOfPolys(), len(cells))):
        return
    for i, p in enumerate(points):
        actual = poly.GetPoint(i)
        for j in range(3):
            check.same("%s: point %d[%d]" % (name, i, j), p[j], actual[j])
    for i, cell in enumerate(cells):
        ids = poly.GetCell(i).GetPointIds()
        actual = [ids.GetId(k) for k in range(ids.GetNumberOfIds())]
        check.same("%s: cell %d point ids" % (name, i), [int(v) for v in cell], actual)

    cell_data = poly.GetCellData()
    scalars = cell_data.GetScalars()
    check.require(scalars is not None and scalars.GetName() == "cp",
                  "%s: active cell scalars are %s, expected cp" % (name, scalars.GetName() if scalars else None))
    for array_name, type_name, components in CELL_ARRAYS:
        array = cell_data.GetArray(array_name)
        if not check.require(array is not None, "%s: no cell array %s" % (name, array_name)):
            continue
        check.require(array.GetDataTypeAsString() == type_name,
                      "%s: %s has type %s, expected %s" % (name, array_name, array.GetDataTypeAsString(), type_name))
        check.require(array.GetNumberOfComponents() == components,
                      "%s: %s has %d components, expected %d" %
                      (name, array_name, array.GetNumberOfComponents(), components))
        values = expected["cell_data"][array_name]
        if not check.require(array.GetNumberOfTuples() == len(values),
                             "%s: %s has %d tuples, expected %d" %
                             (name, array_name, array.GetNumberOfTuples(), len(values))):
            continue
        for i, value in enumerate(values):
            if components == 1:
                check.same("%s: %s[%d]" % (name, array_name, i), value, array.GetValue(i))
            else:
                tup = array.GetTuple(i)
                for j in range(components):
                    check.same("%s: %s[%d][%d]" % (name, array_name, i, j), value[j], tup[j])

    field = poly.GetFieldData()
    step = field.GetAbstractArray("step")
    if check.require(isinstance(step, vtkIntArray) and step.GetNumberOfTuples() == 1,
                     "%s: FieldData step is %r, expected one Int32" % (name, step)):
        check.same("%s: FieldData step" % name, expected["step"], step.GetValue(0))
    time = field.GetAbstractArray("time")
    if check.require(isinstance(time, vtkDoubleArray) and time.GetNumberOfTuples() == 1,
                     "%s: FieldData time is %r, expected one Float64" % (name, time)):
        check.same("%s: FieldData time" % name, expected["time"], time.GetValue(0))
    for key in ("body_names", "component_names"):
        strings = field.GetAbstractArray(key)
        if check.require(isinstance(strings, vtkStringArray),
                         "%s: FieldData %s is %r, expected a vtkStringArray" % (name, key, strings)):
            actual = [strings.GetValue(i) for i in range(strings.GetNumberOfValues())]
            check.same("%s: FieldData %s" % (name, key), expected[key], actual)


def parse_pvd(path):
    root = ET.parse(path).getroot()
    if root.tag != "VTKFile" or root.get("type") != "Collection":
        raise ValueError("%s: root is <%s type=%r>, expected <VTKFile type=\"Collection\">" %
                         (path, root.tag, root.get("type")))
    collection = root.find("Collection")
    if collection is None:
        raise ValueError("%s: no <Collection>" % path)
    return [(float(d.get("timestep", "0")), d.get("file")) for d in collection.findall("DataSet")]


def strict_json(text):
    def reject(constant):
        raise ValueError("non-standard JSON constant %s" % constant)
    return json.loads(text, parse_constant=reject)


def check_run_directory(check, run_dir, expected):
    pvd_path = os.path.join(run_dir, expected["pvd"])
    try:
        entries = parse_pvd(pvd_path)
    except (ET.ParseError, ValueError) as error:
        check.problems.append("%s: %s" % (pvd_path, error))
        return
    steps = expected["steps"]
    check.require(len(entries) == len(steps), "%s: %d DataSets, expected %d" % (pvd_path, len(entries), len(steps)))
    for (time, file), step in zip(entries, steps):
        check.same("%s: timestep of %s" % (pvd_path, file), step["time"], time)
        check.same("%s: file" % pvd_path, step["file"], file)
        path = os.path.join(os.path.dirname(pvd_path), file)
        poly, error = read_with_vtk(path)
        if not check.require(poly is not None, "%s: VTK could not read it: %s" % (path, error)):
            continue
        before = len(check.problems)
        compare_polydata(check, file, poly, step)
        print("vtk_read_check: %s: VTK read %d points, %d cells, %d cell arrays, %d field arrays: %s" %
              (file, poly.GetNumberOfPoints(), poly.GetNumberOfCells(), poly.GetCellData().GetNumberOfArrays(),
               poly.GetFieldData().GetNumberOfArrays(), "ok" if len(check.problems) == before else "DIFFERENT"))

    manifest_path = os.path.join(run_dir, "manifest.json")
    try:
        with open(manifest_path, encoding="utf-8") as f:
            manifest = strict_json(f.read())
        value = manifest["summary"]["diagnostics"][expected["null_diagnostic"]]
        check.require(value is None, "%s: NaN diagnostic stored as %r, expected null" % (manifest_path, value))
    except (ValueError, KeyError) as error:
        check.problems.append("%s: %s" % (manifest_path, error))

    loads_path = os.path.join(run_dir, "loads.csv")
    with open(loads_path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    loads = expected["loads"]
    check.same("%s: header" % loads_path, ["time"] + loads["names"], rows[0])
    check.require(len(rows) - 1 == len(loads["time"]),
                  "%s: %d rows, expected %d" % (loads_path, len(rows) - 1, len(loads["time"])))
    for r, (time, values) in enumerate(zip(loads["time"], loads["rows"])):
        if r + 1 < len(rows):
            check.same("%s: line %d" % (loads_path, r + 2), [time] + values, [float(v) for v in rows[r + 1]])
    print("vtk_read_check: %s (strict JSON, NaN as null) and %s (%d rows): checked" %
          (os.path.basename(manifest_path), os.path.basename(loads_path), len(rows) - 1))


def polydata_from(expected):
    """The expected snapshot as a vtkPolyData with the arrays of our files."""
    poly = vtkPolyData()
    points = vtkPoints()
    points.SetDataTypeToDouble()
    for p in expected["points"]:
        points.InsertNextPoint(p)
    poly.SetPoints(points)
    cells = vtkCellArray()
    for c in expected["cells"]:
        cells.InsertNextCell(len(c), [int(v) for v in c])
    poly.SetPolys(cells)
    for array_name, type_name, components in CELL_ARRAYS:
        array = vtkIntArray() if type_name == "int" else vtkDoubleArray()
        array.SetName(array_name)
        array.SetNumberOfComponents(components)
        for v in expected["cell_data"][array_name]:
            array.InsertNextTuple(v if components > 1 else [v])
        poly.GetCellData().AddArray(array)
    poly.GetCellData().SetActiveScalars("cp")
    step = vtkIntArray()
    step.SetName("step")
    step.InsertNextValue(expected["step"])
    time = vtkDoubleArray()
    time.SetName("time")
    time.InsertNextValue(expected["time"])
    poly.GetFieldData().AddArray(step)
    poly.GetFieldData().AddArray(time)
    for key in ("body_names", "component_names"):
        strings = vtkStringArray()
        strings.SetName(key)
        for s in expected[key]:
            strings.InsertNextValue(s)
        poly.GetFieldData().AddArray(strings)
    return poly


def check_vtk_written(check, writer, workdir, expected):
    """VTK writes, upanel's read_vtp reads: the values must survive exactly."""
    poly = polydata_from(expected)
    for label, ascii, header64 in (("binary-UInt32", False, False), ("binary-UInt64", False, True),
                                   ("ascii", True, True)):
        path = os.path.join(workdir, "vtk_written_%s.vtp" % label)
        w = vtkXMLPolyDataWriter()
        w.SetInputData(poly)
        w.SetFileName(path)
        w.SetCompressorTypeToNone()
        if ascii:
            w.SetDataModeToAscii()
        else:
            w.SetDataModeToBinary()
        if header64:
            w.SetHeaderTypeToUInt64()
        else:
            w.SetHeaderTypeToUInt32()
        if not check.require(w.Write() == 1, "VTK could not write %s" % path):
            continue
        out = path + ".json"
        result = subprocess.run([writer, "dump", path, out], capture_output=True, text=True)
        if not check.require(result.returncode == 0, "read_vtp failed on VTK's %s file: %s" %
                             (label, result.stderr.strip())):
            continue
        with open(out, encoding="utf-8") as f:
            ours = json.load(f)
        before = len(check.problems)
        for key in ("step", "time", "points", "cells", "body_names", "component_names"):
            check.same("read_vtp(VTK %s): %s" % (label, key), expected[key], ours[key])
        for array_name, _, _ in CELL_ARRAYS:
            check.same("read_vtp(VTK %s): %s" % (label, array_name), expected["cell_data"][array_name],
                       ours["cell_data"][array_name])
        print("vtk_read_check: VTK-written %s file read back by read_vtp: %s" %
              (label, "ok" if len(check.problems) == before else "DIFFERENT"))


def negative_controls(check, run_dir, workdir, expected):
    """The checks must be able to fail: VTK must reject a truncated file, and a one-ulp change
    of one value must be reported."""
    before = len(check.problems)
    step = expected["steps"][-1]
    source = os.path.join(run_dir, step["file"])
    truncated = os.path.join(workdir, "truncated.vtp")
    with open(source, "rb") as f:
        data = f.read()
    with open(truncated, "wb") as f:
        f.write(data[: len(data) // 2])
    poly, error = read_with_vtk(truncated)
    check.require(poly is None and error, "negative control: VTK read a truncated file without an error")

    poly, error = read_with_vtk(source)
    perturbed = json.loads(json.dumps(step))
    perturbed["cell_data"]["cp"][1] = math.nextafter(perturbed["cell_data"]["cp"][1], math.inf)
    probe = Checker()
    if poly is not None:
        compare_polydata(probe, "probe", poly, perturbed)
    check.require(len(probe.problems) == 1 and "cp[1]" in probe.problems[0],
                  "negative control: a one-ulp change of cp[1] gave %r, expected one cp[1] mismatch" % probe.problems)
    print("vtk_read_check: negative controls (truncated file rejected by VTK, one-ulp change detected): %s" %
          ("ok" if len(check.problems) == before else "FAILED"))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--writer", required=True, help="path of the vtk_fixture_writer program")
    parser.add_argument("--workdir", required=True, help="scratch directory (emptied first)")
    args = parser.parse_args()

    # VTK's logger would print the negative control's expected errors to stderr; they are
    # collected by the output window in read_with_vtk instead and printed with any mismatch.
    vtkLogger.SetStderrVerbosity(vtkLogger.VERBOSITY_OFF)
    shutil.rmtree(args.workdir, ignore_errors=True)
    os.makedirs(args.workdir)
    result = subprocess.run([args.writer, "write", args.workdir], capture_output=True, text=True)
    if result.returncode != 0:
        sys.stderr.write("vtk_read_check: fixture writer failed (%d): %s\n" % (result.returncode, result.stderr))
        return 1
    with open(os.path.join(args.workdir, "expected.json"), encoding="utf-8") as f:
        expected = json.load(f)
    run_dir = os.path.join(args.workdir, expected["run"])

    check = Checker()
    check_run_directory(check, run_dir, expected)
    check_vtk_written(check, args.writer, args.workdir, expected["steps"][1])
    negative_controls(check, run_dir, args.workdir, expected)

    if check.problems:
        for p in check.problems[:50]:
            print("vtk_read_check: MISMATCH: " + p)
        if len(check.problems) > 50:
            print("vtk_read_check: ... and %d more" % (len(check.problems) - 50))
        print("vtk_read_check: VTK %s disagrees with upanel's files in %d place(s)" %
              (vtkVersion.GetVTKVersion(), len(check.problems)))
        return 1
    print("vtk_read_check: VTK %s and upanel agree on all %d compared values" %
          (vtkVersion.GetVTKVersion(), check.values))
    return 0


if __name__ == "__main__":
    sys.exit(main())
