#!/usr/bin/env python3
"""Reads a regolith ParaView series back with VTK's own reader (python3-vtk9) and checks it
against the run's final_particles.csv, its input particles and the contact law.

    vtk_check.py RUN_DIR SERIES PARTICLES_CSV KN BETA HAMAKER D CUT_FRACTION N_WALLS

Checks, each of which fails with a message naming the array:
  - the .pvd names 3 parts per step, each file exists, the last step is the run's last;
  - the last particles file: one vertex per particle, in id order, position, velocity, spin
    and rotation equal (to the last bit) to final_particles.csv, radius to the input CSV;
    rotation_increment = rotation - the previous step's rotation;
  - contacts: every pair closer than ri + rj is a touching line and no other; each line runs
    from i's centre to j's; the normal force is Jiang's law, kn un - Fv with
    Fv = A B / (6 pi D^3) in contact (B = beta 2 ri rj / (ri + rj)) and the cut plate law
    Fv0 (s^3 - f) / (1 - f), s = D / (D + g) in the gap; vdw_tension = (normal force < 0);
  - walls: one line per wall.
"""
import csv
import math
import os
import sys
import xml.etree.ElementTree as ET

import vtk


def fail(msg):
    print("vtk_check: FAIL: " + msg)
    sys.exit(1)


def read(path):
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    if r.GetErrorCode() != 0:
        fail("%s: reader error %d" % (path, r.GetErrorCode()))
    return r.GetOutput()


def values(a):
    """The tuples of a VTK array (single values for one component), without numpy."""
    nc = a.GetNumberOfComponents()
    if nc == 1:
        return [a.GetValue(k) for k in range(a.GetNumberOfTuples())]
    return [a.GetTuple(k) for k in range(a.GetNumberOfTuples())]


def arr(data, name):
    a = data.GetArray(name)
    if a is None:
        fail("array %s missing" % name)
    return values(a)


def main():
    run_dir, series, pcsv = sys.argv[1], sys.argv[2], sys.argv[3]
    kn, beta, A, D, f = (float(x) for x in sys.argv[4:9])
    n_walls = int(sys.argv[9])
    vdir = os.path.join(run_dir, "vtk")
    pvd = ET.parse(os.path.join(vdir, series + ".pvd")).getroot()
    sets = pvd.find("Collection").findall("DataSet")
    if not sets or len(sets) % 3:
        fail("the collection has %d entries, not 3 per step" % len(sets))
    for s in sets:
        if not os.path.exists(os.path.join(vdir, s.get("file"))):
            fail("the collection names %s, which is missing" % s.get("file"))
    steps = len(sets) // 3
    last = {s.get("name"): os.path.join(vdir, s.get("file")) for s in sets[-3:]}
    prev = os.path.join(vdir, sets[-6].get("file")) if steps >= 2 else None

    fin = list(csv.DictReader(open(os.path.join(run_dir, "final_particles.csv"))))
    inp = list(csv.DictReader(open(pcsv)))
    p = read(last["particles"])
    n = p.GetNumberOfPoints()
    if n != len(fin) or p.GetNumberOfVerts() != n:
        fail("particles: %d points, %d vertices, final_particles.csv has %d rows" % (n, p.GetNumberOfVerts(), len(fin)))
    if float(sets[-3].get("timestep")) != float(fin[0]["time"]):
        fail("the last step's time %s is not the run's last %s" % (sets[-3].get("timestep"), fin[0]["time"]))
    pts = values(p.GetPoints().GetData())
    pd = p.GetPointData()
    vel, spin, rot, rad = arr(pd, "velocity"), arr(pd, "spin"), arr(pd, "rotation"), arr(pd, "radius")
    ids, inc = arr(pd, "id"), arr(pd, "rotation_increment")
    for k, row in enumerate(fin):
        want = [float(row[c]) for c in ("x", "y", "vx", "vy", "omega", "theta")]
        got = [pts[k][0], pts[k][1], vel[k][0], vel[k][1], spin[k], rot[k]]
        if int(row["id"]) != ids[k] or want != got:
            fail("particle %d: vtk %s, final_particles.csv %s" % (k, got, want))
        if rad[k] != float(inp[k]["r"]):
            fail("particle %d: radius %r, input %r" % (k, rad[k], inp[k]["r"]))
    if prev:
        rp = arr(read(prev).GetPointData(), "rotation")
        for k in range(n):
            if inc[k] != rot[k] - rp[k]:
                fail("particle %d: rotation_increment %r is not %r - %r" % (k, inc[k], rot[k], rp[k]))

    c = read(last["contacts"])
    m = c.GetNumberOfLines()
    cd = c.GetCellData()
    fn, touch, ten, pair = arr(cd, "normal_force"), arr(cd, "touching"), arr(cd, "vdw_tension"), arr(cd, "particles")
    cp = values(c.GetPoints().GetData())
    touching = set()
    for i in range(n):
        for j in range(i + 1, n):
            d = math.hypot(pts[j][0] - pts[i][0], pts[j][1] - pts[i][1])
            if d < rad[i] + rad[j]:
                touching.add((i, j))
    seen = set()
    gcut = D * (f ** (-1.0 / 3.0) - 1.0)
    n_ten = 0
    for q in range(m):
        i, j = sorted((int(pair[q][0]), int(pair[q][1])))
        a, b = (int(pair[q][0]), int(pair[q][1]))
        if list(cp[2 * q][:2]) != list(pts[a][:2]) or list(cp[2 * q + 1][:2]) != list(pts[b][:2]):
            fail("contact %d (%d, %d): the line does not join the centres" % (q, a, b))
        d = math.hypot(pts[j][0] - pts[i][0], pts[j][1] - pts[i][1])
        un = rad[i] + rad[j] - d
        rc = 2 * rad[i] * rad[j] / (rad[i] + rad[j])
        fv0 = A * beta * rc / (6 * math.pi * D ** 3)
        if un >= 0:
            fv = fv0
        else:
            s = D / (D - un)
            fv = fv0 * (s ** 3 - f) / (1 - f) if -un < gcut else 0.0
        want = kn * max(un, 0.0) - fv
        if abs(fn[q] - want) > 1e-9 * (abs(want) + fv0):
            fail("contact (%d, %d): normal force %r, the law gives %r" % (i, j, fn[q], want))
        if bool(touch[q]) != (un > 0):
            fail("contact (%d, %d): touching = %d at overlap %g" % (i, j, touch[q], un))
        if bool(ten[q]) != (fn[q] < 0):
            fail("contact (%d, %d): vdw_tension = %d with normal force %g" % (i, j, ten[q], fn[q]))
        n_ten += int(ten[q])
        if un > 0:
            seen.add((i, j))
    if seen != touching:
        fail("touching contacts: %d in the file, %d pairs overlap (%s missing)" %
             (len(seen), len(touching), sorted(touching - seen)[:5]))
    w = read(last["walls"])
    if w.GetNumberOfLines() != n_walls:
        fail("walls: %d lines, the scene has %d" % (w.GetNumberOfLines(), n_walls))
    print("vtk_check: ok: %d steps, %d particles, %d contacts (%d touching, %d in van der Waals tension), %d walls"
          % (steps, n, m, len(seen), n_ten, n_walls))


main()
