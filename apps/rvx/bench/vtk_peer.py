#!/usr/bin/python3
"""VTK's CPU ray caster (vtkFixedPointVolumeRayCastMapper) as a peer of `rvx bench`.

Run by apps/rvx/bench/vtk_peer.cpp as a subprocess (under xvfb-run where there is no display);
it is not a build or test dependency. Commands arrive as JSON lines on stdin; each reply is one
line on stdout starting with "RVXPEER " (xvfb-run merges the child's stderr into its stdout, so
VTK's own messages may appear between replies and are ignored by the bench).

  {"cmd": "load", "raw": PATH, "dims": [nx, ny, nz], "spacing": [sx, sy, sz], "type": "int16"}
      little-endian voxels, x fastest; VTK's world is the volume's own frame (index * spacing)
  {"cmd": "setup", "points": [[value, r, g, b, a], ...], "opacity_unit_distance_mm": u,
   "step_mm": s, "shading": bool, "phong": [ambient, diffuse, specular, power], "threads": n,
   "width": w, "height": h, "background": [r, g, b],
   "camera": {"position": [...], "focal_point": [...], "view_up": [...], "parallel": bool,
              "parallel_scale": mm, "view_angle_deg": deg}}
  {"cmd": "render", "frames": n}   -> {"wall_ms": [...], "mapper_ms": [...]}
  {"cmd": "image", "path": PATH}   -> raw RGB bytes, top row first (as vtkImageWriter writes them)
  {"cmd": "quit"}
"""
import json
import sys
import time


def reply(obj):
    sys.stdout.write("RVXPEER " + json.dumps(obj) + "\n")
    sys.stdout.flush()


try:
    from vtkmodules.vtkCommonCore import vtkMultiThreader, vtkVersion
    from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
    from vtkmodules.vtkIOImage import vtkImageReader2, vtkImageWriter
    from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer, vtkRenderWindow,
                                             vtkVolume, vtkVolumeProperty, vtkWindowToImageFilter)
    from vtkmodules.vtkRenderingVolume import vtkFixedPointVolumeRayCastMapper
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (registers the OpenGL render window)
    import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401
except ImportError as e:  # the peer is optional: say why and stop
    reply({"ready": False, "why": "VTK 9 Python modules not found (" + str(e) + "); "
           "install them with packaging/install-bench-peers.sh"})
    sys.exit(0)


class Peer:
    def __init__(self):
        self.reader = None
        self.mapper = vtkFixedPointVolumeRayCastMapper()
        self.volume = vtkVolume()
        self.prop = vtkVolumeProperty()
        self.renderer = vtkRenderer()
        self.window = vtkRenderWindow()
        self.window.SetOffScreenRendering(1)
        self.window.AddRenderer(self.renderer)
        self.volume.SetMapper(self.mapper)
        self.volume.SetProperty(self.prop)
        self.renderer.AddVolume(self.volume)

    def load(self, c):
        types = {"uint8": "SetDataScalarTypeToUnsignedChar", "int16": "SetDataScalarTypeToShort",
                 "uint16": "SetDataScalarTypeToUnsignedShort", "float32": "SetDataScalarTypeToFloat"}
        t0 = time.perf_counter()
        r = vtkImageReader2()
        r.SetFileName(c["raw"])
        getattr(r, types[c["type"]])()
        r.SetDataByteOrderToLittleEndian()
        r.FileLowerLeftOn()  # voxel row 0 is y = 0 (by default the reader flips the rows)
        r.SetFileDimensionality(3)
        nx, ny, nz = c["dims"]
        r.SetDataExtent(0, nx - 1, 0, ny - 1, 0, nz - 1)
        r.SetDataSpacing(*c["spacing"])
        r.SetDataOrigin(0.0, 0.0, 0.0)
        r.Update()
        self.reader = r
        self.mapper.SetInputConnection(r.GetOutputPort())
        return {"ok": True, "load_ms": 1000.0 * (time.perf_counter() - t0)}

    def setup(self, c):
        color = vtkColorTransferFunction()
        opacity = vtkPiecewiseFunction()
        for v, red, green, blue, a in c["points"]:
            color.AddRGBPoint(v, red, green, blue)
            opacity.AddPoint(v, a)
        p = self.prop
        p.SetColor(color)
        p.SetScalarOpacity(opacity)
        p.SetScalarOpacityUnitDistance(c["opacity_unit_distance_mm"])
        p.SetInterpolationTypeToLinear()
        if c.get("shading"):
            ambient, diffuse, specular, power = c["phong"]
            p.ShadeOn()
            p.SetAmbient(ambient)
            p.SetDiffuse(diffuse)
            p.SetSpecular(specular)
            p.SetSpecularPower(power)
        else:
            p.ShadeOff()
        m = self.mapper
        m.SetAutoAdjustSampleDistances(0)
        m.SetLockSampleDistanceToInputSpacing(0)
        m.SetSampleDistance(c["step_mm"])
        m.SetInteractiveSampleDistance(c["step_mm"])
        m.SetImageSampleDistance(1.0)
        m.SetMinimumImageSampleDistance(1.0)
        m.SetMaximumImageSampleDistance(1.0)
        threads = int(c.get("threads", 0))
        if threads > 0:
            vtkMultiThreader.SetGlobalMaximumNumberOfThreads(threads)
            m.SetNumberOfThreads(threads)
        self.renderer.SetBackground(*c.get("background", [0.0, 0.0, 0.0]))
        self.window.SetSize(int(c["width"]), int(c["height"]))
        cam = self.renderer.GetActiveCamera()
        v = c["camera"]
        cam.SetPosition(*v["position"])
        cam.SetFocalPoint(*v["focal_point"])
        cam.SetViewUp(*v["view_up"])
        if v.get("parallel", True):
            cam.ParallelProjectionOn()
            cam.SetParallelScale(v["parallel_scale"])
        else:
            cam.ParallelProjectionOff()
            cam.SetViewAngle(v["view_angle_deg"])
        # Clipping planes wide enough for the whole volume (ResetCameraClippingRange would move
        # nothing but the planes).
        self.renderer.ResetCameraClippingRange()
        return {"ok": True, "threads": m.GetNumberOfThreads()}

    def render(self, c):
        wall, mapper = [], []
        cam = self.renderer.GetActiveCamera()
        for _ in range(int(c.get("frames", 1))):
            cam.Modified()  # a new frame each time, as a turning view would need
            t0 = time.perf_counter()
            self.window.Render()
            wall.append(1000.0 * (time.perf_counter() - t0))
            mapper.append(1000.0 * self.mapper.GetTimeToDraw())
        return {"wall_ms": wall, "mapper_ms": mapper}

    def image(self, c):
        grab = vtkWindowToImageFilter()
        grab.SetInput(self.window)
        grab.SetInputBufferTypeToRGB()
        grab.ReadFrontBufferOff()
        grab.Update()
        w = vtkImageWriter()
        w.SetInputConnection(grab.GetOutputPort())
        w.SetFileDimensionality(2)
        w.SetFileName(c["path"])
        w.Write()
        ext = grab.GetOutput().GetExtent()
        # vtkImageWriter writes the top row first (the window's image is bottom-up in memory).
        return {"ok": True, "width": ext[1] - ext[0] + 1, "height": ext[3] - ext[2] + 1, "rows": "top-down"}


def main():
    peer = Peer()
    reply({"ready": True, "vtk": vtkVersion.GetVTKVersion()})
    for line in sys.stdin:
        line = line.strip()
        if not line:
            continue
        try:
            c = json.loads(line)
            cmd = c.get("cmd")
            if cmd == "quit":
                reply({"ok": True})
                return
            handler = {"load": peer.load, "setup": peer.setup, "render": peer.render, "image": peer.image}.get(cmd)
            reply(handler(c) if handler else {"ok": False, "why": "unknown command " + str(cmd)})
        except Exception as e:  # noqa: BLE001  (any failure goes back to the bench as a message)
            reply({"ok": False, "why": type(e).__name__ + ": " + str(e)})


main()
