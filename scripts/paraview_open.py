#!/usr/bin/env python3
"""Open a fracviz run in ParaView with its spheres, contacts and walls set up (docs/paraview.md).

    pvpython scripts/paraview_open.py RUN_DIR [--variant NAME] [--state FILE.pvsm]
    python3  scripts/paraview_open.py RUN_DIR [--variant NAME] --plan

RUN_DIR is a run's output folder (output/box3d) or one variant's folder in it (output/box3d/base).
Under pvpython (or ParaView's Python shell) it loads the variant's frames and sets them up:
spheres as Point Gaussian spheres of their own radius, translucent, coloured by speed; contacts
as tubes over them, coloured by the normal force; the walls faint. --state also saves that as a
ParaView state file. --plan needs only VTK's Python module (Debian: python3-vtk9): it prints what
would be opened and how, as JSON, without ParaView.
"""
import argparse
import json
import os
import sys

SPHERE_OPACITY = 0.35  # the contacts show through the spheres
WALL_OPACITY = 0.2
TUBE_FRACTION = 0.2  # a contact tube's radius, as a fraction of the smallest sphere radius


def variant_folder(run_dir, variant):
    """The folder holding frames/: RUN_DIR itself, or its variant (named, or the only one)."""
    if os.path.isdir(os.path.join(run_dir, "frames")):
        return run_dir
    if variant:
        folder = os.path.join(run_dir, variant)
        if not os.path.isdir(os.path.join(folder, "frames")):
            sys.exit(f"paraview_open: {folder} has no frames/ folder (is {variant} a variant of this run?)")
        return folder
    variants = sorted(d for d in os.listdir(run_dir) if os.path.isdir(os.path.join(run_dir, d, "frames")))
    if not variants:
        sys.exit(f"paraview_open: {run_dir} has no frames/ folder, nor a variant folder with one "
                 "(was the run made with output.vtk false?)")
    if len(variants) > 1:
        sys.exit(f"paraview_open: {run_dir} holds {len(variants)} variants; name one with --variant "
                 f"({', '.join(variants)})")
    return os.path.join(run_dir, variants[0])


def first_frame(pvd):
    """The file of the first frame a .pvd lists, or None."""
    import xml.etree.ElementTree as ET
    sets = ET.parse(pvd).getroot().iter("DataSet")
    first = next(sets, None)
    return None if first is None else os.path.join(os.path.dirname(pvd), first.get("file"))


def smallest_radius(particles_file):
    """The smallest sphere radius of a particles_NNNNNN.vtp (or .vtu), read with VTK's own reader."""
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader, vtkXMLUnstructuredGridReader
    reader = vtkXMLUnstructuredGridReader() if particles_file.endswith(".vtu") else vtkXMLPolyDataReader()
    reader.SetFileName(particles_file)
    reader.Update()
    radius = reader.GetOutput().GetPointData().GetArray("radius")
    if radius is None or radius.GetNumberOfTuples() == 0:
        sys.exit(f"paraview_open: {particles_file} has no spheres (no radius array)")
    return min(radius.GetValue(k) for k in range(radius.GetNumberOfTuples()))


def plan(run_dir, variant):
    """What to open and how: the files, each one's representation and settings."""
    folder = variant_folder(run_dir, variant)
    frames = os.path.join(folder, "frames")
    particles, contacts = (os.path.join(frames, f) for f in ("particles.pvd", "contacts.pvd"))
    for f in (particles, contacts):
        if not os.path.isfile(f):
            sys.exit(f"paraview_open: {f} is missing (the run is not complete, or not a fracviz run)")
    first = first_frame(particles)
    if first is None:
        sys.exit(f"paraview_open: {particles} lists no frame yet")
    walls = os.path.join(frames, "walls" + os.path.splitext(first)[1])  # .vtp, or .vtu (--vtk-format vtu)
    tube = TUBE_FRACTION * smallest_radius(first)
    return {
        "folder": folder,
        "spheres": {"file": particles, "representation": "Point Gaussian", "shader": "Sphere",
                    "scale_array": "radius", "gaussian_radius": 1.0, "opacity": SPHERE_OPACITY,
                    "colour": ["velocity", "Magnitude"]},
        "contacts": {"file": contacts, "filter": "Tube", "tube_radius": tube,
                     "colour": ["normal_force", "Magnitude"]},
        "walls": {"file": walls, "opacity": WALL_OPACITY} if os.path.isfile(walls) else None,
    }


def open_in_paraview(p, state):
    from paraview import simple as pv  # only under pvpython or ParaView's shell
    view = pv.GetActiveViewOrCreate("RenderView")
    spheres = pv.PVDReader(registrationName="spheres", FileName=p["spheres"]["file"])
    shown = pv.Show(spheres, view)
    shown.SetRepresentationType(p["spheres"]["representation"])
    shown.ShaderPreset = p["spheres"]["shader"]
    shown.ScaleByArray = 1
    shown.ScaleArray = ["POINTS", p["spheres"]["scale_array"]]
    shown.UseScaleFunction = 0
    shown.GaussianRadius = p["spheres"]["gaussian_radius"]
    shown.Opacity = p["spheres"]["opacity"]
    pv.ColorBy(shown, ("POINTS",) + tuple(p["spheres"]["colour"]))
    contacts = pv.PVDReader(registrationName="contacts", FileName=p["contacts"]["file"])
    tubes = pv.Tube(registrationName="contact tubes", Input=contacts)
    tubes.Radius = p["contacts"]["tube_radius"]
    pv.ColorBy(pv.Show(tubes, view), ("CELLS",) + tuple(p["contacts"]["colour"]))
    if p["walls"]:
        read = pv.XMLUnstructuredGridReader if p["walls"]["file"].endswith(".vtu") else pv.XMLPolyDataReader
        walls = read(registrationName="walls", FileName=[p["walls"]["file"]])
        pv.Show(walls, view).Opacity = p["walls"]["opacity"]
    pv.GetAnimationScene().UpdateAnimationUsingDataTimeSteps()
    view.ResetCamera()
    pv.Render(view)
    if state:
        pv.SaveState(state)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("run_dir", metavar="RUN_DIR", help="the run's output folder, or one variant's folder in it")
    parser.add_argument("--variant", help="the variant to open (needed when the run has several)")
    parser.add_argument("--plan", action="store_true", help="print what would be opened, as JSON; needs no ParaView")
    parser.add_argument("--state", metavar="FILE.pvsm", help="also save the set-up as a ParaView state file")
    args = parser.parse_args()
    if not os.path.isdir(args.run_dir):
        sys.exit(f"paraview_open: {args.run_dir} is not a folder")
    p = plan(args.run_dir, args.variant)
    if args.plan:
        json.dump(p, sys.stdout, indent=2)
        print()
        return
    try:
        import paraview.simple  # noqa: F401
    except ImportError:
        sys.exit("paraview_open: this needs ParaView's Python (run it with pvpython, under xvfb-run -a without a "
                 "display: docs/paraview.md); --plan shows what it would open")
    open_in_paraview(p, args.state)


if __name__ == "__main__":
    main()
