"""ParaView (pvpython) screenshot of a sandsph run, as a user would see it:
open snapshots.xdmf, last time step, particles as points coloured by a
field. Usage (no display needed):

  xvfb-run -a pvpython tools/paraview_screenshot.py RUN_DIR OUT.png [FIELD]
"""
import sys

from paraview.simple import (ColorBy, GetActiveViewOrCreate, GetAnimationScene, GetColorTransferFunction,
                             OpenDataFile, ResetCamera, SaveScreenshot, Show)

run, out = sys.argv[1], sys.argv[2]
field = sys.argv[3] if len(sys.argv) > 3 else "plastic_strain"
src = OpenDataFile(run + "/snapshots.xdmf")
scene = GetAnimationScene()
scene.UpdateAnimationUsingDataTimeSteps()
scene.AnimationTime = src.TimestepValues[-1] if src.TimestepValues else 0.0
view = GetActiveViewOrCreate("RenderView")
view.ViewSize = [1400, 500]
view.Background = [1, 1, 1]
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass
disp = Show(src, view)
disp.SetRepresentationType("Point Gaussian")  # discs of a spacing: reads like the matplotlib figures
disp.GaussianRadius = 0.0012
disp.ShaderPreset = "Plain circle"
ColorBy(disp, ("POINTS", field))
lut = GetColorTransferFunction(field)
lut.ApplyPreset("Viridis (matplotlib)", True)
disp.SetScalarBarVisibility(view, True)
ResetCamera()
b = src.GetDataInformation().GetBounds()
cx, cy = 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3])
view.CameraParallelProjection = 1
view.CameraPosition = [cx, cy, 1.0]
view.CameraFocalPoint = [cx, cy, 0.0]
view.CameraViewUp = [0, 1, 0]
view.CameraParallelScale = 0.6 * max(b[3] - b[2], (b[1] - b[0]) * 500 / 1400)
view.OrientationAxesVisibility = 0
SaveScreenshot(out, view, ImageResolution=[1400, 500])
print("wrote", out)
