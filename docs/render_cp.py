"""Render the surface Cp of an `aerotsd run --vtk` collection to a PNG with ParaView.

    xvfb-run -s "-screen 0 1280x1024x24 +extension GLX" pvpython docs/render_cp.py OUT/solution.vtm docs/agard445_cp_upper.png
    xvfb-run -s "-screen 0 1280x1024x24 +extension GLX" pvpython docs/render_cp.py OUT/solution.vtm docs/tail_cp_upper.png --view iso --title "Cp (upper side; fin: left side)"

Every block's surface is coloured by ``--field`` (default ``cp_upper``: the +z_b side, the upper
side of a horizontal surface; blue: suction), the free stream from left to right (x aft).
``--view top`` looks down the global z axis (one wing); ``iso`` from above, upstream and to the
left, so that a vertical block (a fin, in the plane y = 0) is seen beside the horizontal one.
Needs ParaView's Python (Debian: paraview, python3-paraview) and a display (Debian's build has no
off-screen OpenGL: run it under Xvfb with GLX, e.g. `xvfb-run -s "-screen 0 1280x1024x24 +extension GLX"`).
"""

import argparse

from paraview.simple import (ColorBy, ExtractBlock, ExtractSurface, FeatureEdges, GetActiveViewOrCreate,
                             GetColorTransferFunction, GetScalarBar, Render, ResetCamera, SaveScreenshot, Show, XMLMultiBlockDataReader)

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("vtm", help="the .vtm collection written by --vtk (solution.vtm)")
ap.add_argument("png", help="the image to write")
ap.add_argument("--field", default="cp_upper", help="surface cell array to colour by (default cp_upper)")
ap.add_argument("--view", choices=("top", "iso"), default="top")
ap.add_argument("--title", default=None, help="scalar bar title (default: 'Cp (upper surface)' for cp_upper)")
ap.add_argument("--size", type=int, nargs=2, default=[1200, 800], metavar=("W", "H"))
args = ap.parse_args()

reader = XMLMultiBlockDataReader(FileName=[args.vtm])
reader.UpdatePipeline()
surfaces = ExtractBlock(Input=reader)
surfaces.Selectors = ["//surface"]
surfaces.UpdatePipeline()
x0, x1, y0, y1, z0, z1 = surfaces.GetDataInformation().GetBounds()
view = GetActiveViewOrCreate("RenderView")
view.ViewSize = list(args.size)
view.UseColorPaletteForBackground = 0
view.Background = [1.0, 1.0, 1.0]
view.OrientationAxesVisibility = 1
shown = Show(surfaces, view)
shown.Ambient, shown.Diffuse = 0.6, 0.4      # mostly unlit: colours close to the colour map's, faces told apart
ColorBy(shown, ("CELLS", args.field))
edges = Show(FeatureEdges(Input=ExtractSurface(Input=surfaces)), view)     # the outline of every surface, in black
edges.ColorArrayName = [None, ""]
edges.AmbientColor = edges.DiffuseColor = [0.0, 0.0, 0.0]
edges.LineWidth = 1.5
lut = GetColorTransferFunction(args.field)
lut.ApplyPreset("Cool to Warm", True)
shown.SetScalarBarVisibility(view, True)
bar = GetScalarBar(lut, view)
bar.Title = args.title or ("Cp (upper surface)" if args.field == "cp_upper" else args.field)
bar.ComponentTitle = ""
bar.RangeLabelFormat = "%.2f"
bar.TitleColor = bar.LabelColor = [0.0, 0.0, 0.0]
centre = [0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.5 * (z0 + z1)]
view.CameraFocalPoint = centre
if args.view == "top":
    view.CameraPosition = [centre[0], centre[1], centre[2] + 10.0]
    view.CameraViewUp = [0.0, 1.0, 0.0]
else:
    view.CameraPosition = [centre[0] - 2.0, centre[1] - 5.0, centre[2] + 10.0]
    view.CameraViewUp = [0.0, 0.0, 1.0]
ResetCamera()
view.GetActiveCamera().Dolly(1.4)          # the surfaces fill the picture (ResetCamera fits their bounding sphere)
Render()
SaveScreenshot(args.png, view, ImageResolution=list(args.size))
