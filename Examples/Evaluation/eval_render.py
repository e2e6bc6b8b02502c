"""Side-by-side renders of evaluate.py (run in a worker process, under xvfb-run when there is no display)."""
from eval_measure import read_ply


def render(spec):
    """Side-by-side renders: the input (features in red) and each method's output, edges on."""
    from vtkmodules.vtkCommonColor import vtkNamedColors  # noqa: F401 (loads colour names)
    from vtkmodules.vtkIOImage import vtkPNGWriter
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
    from vtkmodules.vtkRenderingCore import (vtkActor, vtkPolyDataMapper, vtkRenderer,
                                             vtkRenderWindow, vtkTextActor,
                                             vtkWindowToImageFilter)
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
    import vtkmodules.vtkRenderingFreeType  # noqa: F401
    import vtkmodules.vtkInteractionStyle  # noqa: F401

    panels = [("input (features red), %d faces" % spec["input_faces"], spec["input"], True)]
    panels += [(label, path, False) for label, path in spec["outputs"]]
    size = spec.get("size", 420)
    win = vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(size * len(panels), size)
    camera = None
    for i, (label, path, is_input) in enumerate(panels):
        if is_input:
            r = vtkXMLPolyDataReader()
            r.SetFileName(path)
            r.Update()
            poly = r.GetOutput()
        else:
            poly = read_ply(path)
        mapper = vtkPolyDataMapper()
        mapper.SetInputData(poly)
        actor = vtkActor()
        actor.SetMapper(mapper)
        if is_input and poly.GetPointData().GetArray("IsFeature"):
            from vtkmodules.vtkCommonCore import vtkLookupTable

            lut = vtkLookupTable()
            lut.SetNumberOfTableValues(2)
            lut.SetTableValue(0, 0.85, 0.85, 0.85, 1)
            lut.SetTableValue(1, 0.9, 0.1, 0.1, 1)
            lut.Build()
            mapper.SetScalarModeToUsePointFieldData()
            mapper.SelectColorArray("IsFeature")
            mapper.SetLookupTable(lut)
            mapper.SetScalarRange(0, 1)
            mapper.SetColorModeToMapScalars()  # uint8 would be taken as colours otherwise
            mapper.ScalarVisibilityOn()
        else:
            mapper.ScalarVisibilityOff()
            actor.GetProperty().SetColor(0.85, 0.85, 0.85)
            # edges show the triangle density; beyond ~8000 faces at this size they only blacken
            actor.GetProperty().SetEdgeVisibility(spec.get("edges", poly.GetNumberOfPolys() <= 8000))
            actor.GetProperty().SetEdgeColor(0.15, 0.15, 0.3)
            actor.GetProperty().SetLineWidth(0.6)
        ren = vtkRenderer()
        ren.SetViewport(i / len(panels), 0, (i + 1) / len(panels), 1)
        ren.SetBackground(1, 1, 1)
        ren.AddActor(actor)
        txt = vtkTextActor()
        txt.SetInput(label)
        txt.GetTextProperty().SetFontSize(15)
        txt.GetTextProperty().SetColor(0, 0, 0)
        txt.SetPosition(8, size - 26)
        ren.AddActor2D(txt)
        if camera is None:
            ren.ResetCamera()
            camera = ren.GetActiveCamera()
            camera.Elevation(-50)
            camera.Azimuth(30)
            camera.OrthogonalizeViewUp()
            ren.ResetCamera()
            camera.Zoom(spec.get("zoom", 1.3))  # "zoom" > 1.3: a close-up of the scene's centre
        else:
            ren.SetActiveCamera(camera)
        win.AddRenderer(ren)
    win.Render()
    grab = vtkWindowToImageFilter()
    grab.SetInput(win)
    grab.Update()
    w = vtkPNGWriter()
    w.SetInputConnection(grab.GetOutputPort())
    w.SetFileName(spec["png"])
    w.Write()
    return {"png": spec["png"]}


