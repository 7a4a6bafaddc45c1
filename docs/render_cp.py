"""Render the upper-surface Cp of an `aerotsd run --vtk` collection to a PNG with ParaView.

    xvfb-run -s "-screen 0 1280x1024x24 +extension GLX" pvpython docs/render_cp.py OUT/solution.vtm docs/agard445_cp_upper.png

Every block's surface is coloured by ``cp_upper`` (blue: suction), seen from above (+z), the
free stream from left to right (x aft). Needs ParaView's Python (Debian: paraview, python3-paraview) and a display (Debian's build has no
off-screen OpenGL: run it under Xvfb with GLX, e.g. `xvfb-run -s "-screen 0 1280x1024x24 +extension GLX"`).
"""

import sys

from paraview.simple import (ColorBy, ExtractBlock, GetActiveViewOrCreate, GetColorTransferFunction,
                             GetScalarBar, Render, ResetCamera, SaveScreenshot, Show, XMLMultiBlockDataReader)

src, png = sys.argv[1], sys.argv[2]
reader = XMLMultiBlockDataReader(FileName=[src])
reader.UpdatePipeline()
surfaces = ExtractBlock(Input=reader)
surfaces.Selectors = ["//surface"]
view = GetActiveViewOrCreate("RenderView")
view.ViewSize = [1200, 800]
view.UseColorPaletteForBackground = 0
view.Background = [1.0, 1.0, 1.0]
view.OrientationAxesVisibility = 1
shown = Show(surfaces, view)
ColorBy(shown, ("CELLS", "cp_upper"))
lut = GetColorTransferFunction("cp_upper")
lut.ApplyPreset("Cool to Warm", True)
shown.SetScalarBarVisibility(view, True)
bar = GetScalarBar(lut, view)
bar.Title = "Cp (upper surface)"
bar.ComponentTitle = ""
bar.TitleColor = bar.LabelColor = [0.0, 0.0, 0.0]
view.CameraPosition = [1.0, 0.7, 10.0]
view.CameraFocalPoint = [1.0, 0.7, 0.0]
view.CameraViewUp = [0.0, 1.0, 0.0]
ResetCamera()
Render()
SaveScreenshot(png, view, ImageResolution=[1200, 800])
