#!/usr/bin/python3
"""vtk-oneshot.py VOLUME.nii.gz OUT.png [--lo L --hi H --alpha A] [--size N]

One-shot render of a NIfTI volume with VTK's CPU ray caster
(vtkFixedPointVolumeRayCastMapper, Debian's python3-vtk9), offscreen,
with the look shearwarp gives it by default: an opacity ramp from 0 at lo
to alpha at hi, a colour ramp from grey 0.3 to white over the same range,
Phong shading, one sample a voxel, a parallel view from anterior (RAS +y),
superior up. The defaults are the ramp shearwarp chose for Colin27
(`shearwarp info ch2better.nii.gz`: "ramp 94.0054 .. 117.001, opacity 0
to 0.5"). Prints one line: the milliseconds from opening the file to the
PNG written, and those of each step. Needs an X display: run it under
xvfb-run (Debian's xvfb).
"""
import argparse
import sys
import time

t_start = time.perf_counter()
import vtkmodules.all as vtk  # noqa: E402

t_import = time.perf_counter()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("volume")
    ap.add_argument("out")
    ap.add_argument("--lo", type=float, default=94.0054)
    ap.add_argument("--hi", type=float, default=117.001)
    ap.add_argument("--alpha", type=float, default=0.5)
    ap.add_argument("--size", type=int, default=512)
    ap.add_argument("--threads", type=int, default=2)
    a = ap.parse_args()

    vtk.vtkMultiThreader.SetGlobalMaximumNumberOfThreads(a.threads)
    t0 = time.perf_counter()
    reader = vtk.vtkNIFTIImageReader()
    reader.SetFileName(a.volume)
    reader.Update()
    t_read = time.perf_counter()
    image = reader.GetOutput()
    spacing = image.GetSpacing()

    opacity = vtk.vtkPiecewiseFunction()
    opacity.AddPoint(a.lo, 0.0)
    opacity.AddPoint(a.hi, a.alpha)
    colour = vtk.vtkColorTransferFunction()
    colour.AddRGBPoint(a.lo, 0.3, 0.3, 0.3)
    colour.AddRGBPoint(a.hi, 1.0, 1.0, 1.0)
    prop = vtk.vtkVolumeProperty()
    prop.SetScalarOpacity(opacity)
    prop.SetColor(colour)
    prop.SetInterpolationTypeToLinear()
    prop.ShadeOn()
    # opacities are per voxel, as shearwarp's
    prop.SetScalarOpacityUnitDistance(min(spacing))

    mapper = vtk.vtkFixedPointVolumeRayCastMapper()
    mapper.SetInputConnection(reader.GetOutputPort())
    mapper.SetNumberOfThreads(a.threads)
    mapper.SetAutoAdjustSampleDistances(0)
    mapper.SetSampleDistance(min(spacing))
    volume = vtk.vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)

    ren = vtk.vtkRenderer()
    ren.AddVolume(volume)
    ren.SetBackground(0, 0, 0)
    win = vtk.vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.AddRenderer(ren)
    win.SetSize(a.size, a.size)
    cam = ren.GetActiveCamera()
    cam.ParallelProjectionOn()
    cx, cy, cz = volume.GetCenter()
    cam.SetFocalPoint(cx, cy, cz)
    cam.SetPosition(cx, cy + 1000.0, cz)
    cam.SetViewUp(0, 0, 1)
    ren.ResetCamera()
    win.Render()
    t_render = time.perf_counter()

    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(win)
    grab.Update()
    png = vtk.vtkPNGWriter()
    png.SetFileName(a.out)
    png.SetInputConnection(grab.GetOutputPort())
    png.Write()
    t_end = time.perf_counter()
    print("vtk file_to_png_ms %.1f read_ms %.1f render_ms %.1f write_ms %.1f "
          "import_ms %.1f" % ((t_end - t0) * 1e3, (t_read - t0) * 1e3,
                              (t_render - t_read) * 1e3, (t_end - t_render) * 1e3,
                              (t_import - t_start) * 1e3))
    return 0


if __name__ == "__main__":
    sys.exit(main())
