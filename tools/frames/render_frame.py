"""render_frame.py - one frame of a demsim ParaView series (vtk=DIR) rendered with VTK,
off screen: the discs as disks coloured by their pressure (-(s11 + s22) / 2), the
contacts as lines coloured by fn (the force chains), the walls. What a ParaView user
sees, as a PNG; docs/figures/vtk_frame.png is made by `make frame-figure`.

    xvfb-run -a /usr/bin/python3 tools/frames/render_frame.py DIR STEP OUT.png
"""
import sys

import vtk


def read(path):
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()


def main():
    d, step, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    discs = read("%s/discs_%010d.vtp" % (d, step))
    contacts = read("%s/contacts_%010d.vtp" % (d, step))
    n = discs.GetNumberOfPoints()
    stress = discs.GetPointData().GetArray("stress")
    pressure = vtk.vtkDoubleArray()
    pressure.SetName("pressure")
    for i in range(n):
        s = stress.GetTuple9(i)
        pressure.InsertNextValue(-(s[0] + s[4]) / 2.0)
    discs.GetPointData().AddArray(pressure)
    radius = discs.GetPointData().GetArray("radius")
    # Glyphs scaled by the radius, coloured by the pressure (two arrays: scale, colour).
    disk = vtk.vtkDiskSource()
    disk.SetInnerRadius(0.0)
    disk.SetOuterRadius(1.0)
    disk.SetCircumferentialResolution(48)
    g = vtk.vtkGlyph3D()
    g.SetSourceConnection(disk.GetOutputPort())
    g.SetInputData(discs)
    g.SetInputArrayToProcess(0, 0, 0, vtk.vtkDataObject.FIELD_ASSOCIATION_POINTS, "radius")
    g.SetInputArrayToProcess(3, 0, 0, vtk.vtkDataObject.FIELD_ASSOCIATION_POINTS, "pressure")
    g.SetScaleModeToScaleByScalar()
    g.SetColorModeToColorByScalar()
    g.SetScaleFactor(0.97)
    lut = vtk.vtkLookupTable()
    lut.SetHueRange(0.62, 0.0)
    lut.Build()
    dm = vtk.vtkPolyDataMapper()
    dm.SetInputConnection(g.GetOutputPort())
    dm.SetLookupTable(lut)
    dm.SetScalarModeToUsePointFieldData()
    dm.SelectColorArray("pressure")
    lo, hi = pressure.GetRange()
    dm.SetScalarRange(max(lo, 0.0), hi if hi > 0 else 1.0)
    da = vtk.vtkActor()
    da.SetMapper(dm)
    da.GetProperty().SetOpacity(0.85)
    # Contacts (kind 0, 1): lines coloured by fn; the walls (kind 2) black.
    keep = []  # the filters must outlive the pipeline built from their output ports

    def kinds(lo, hi):
        t = vtk.vtkThreshold()
        t.SetInputData(contacts)
        t.SetInputArrayToProcess(0, 0, 0, vtk.vtkDataObject.FIELD_ASSOCIATION_CELLS, "kind")
        t.SetLowerThreshold(lo)
        t.SetUpperThreshold(hi)
        t.SetThresholdFunction(vtk.vtkThreshold.THRESHOLD_BETWEEN)
        geo = vtk.vtkGeometryFilter()
        geo.SetInputConnection(t.GetOutputPort())
        keep.extend((t, geo))
        return geo
    wm = vtk.vtkPolyDataMapper()
    wm.SetInputConnection(kinds(2, 2).GetOutputPort())
    wm.ScalarVisibilityOff()
    wa = vtk.vtkActor()
    wa.SetMapper(wm)
    wa.GetProperty().SetColor(0, 0, 0)
    wa.GetProperty().SetLineWidth(4.0)
    cm = vtk.vtkPolyDataMapper()
    cm.SetInputConnection(kinds(0, 1).GetOutputPort())
    cm.SetScalarModeToUseCellFieldData()
    cm.SelectColorArray("fn")
    grey = vtk.vtkLookupTable()
    grey.SetHueRange(0, 0)
    grey.SetSaturationRange(0, 0)
    grey.SetValueRange(0.85, 0.0)
    grey.Build()
    cm.SetLookupTable(grey)
    fn = contacts.GetCellData().GetArray("fn")
    cm.SetScalarRange(0.0, max(fn.GetRange()[1], 1.0))
    ca = vtk.vtkActor()
    ca.SetMapper(cm)
    ca.GetProperty().SetLineWidth(3.0)
    ca.SetPosition(0, 0, 0.01)  # above the disks
    bar = vtk.vtkScalarBarActor()
    bar.SetLookupTable(dm.GetLookupTable())
    bar.SetTitle("pressure")
    bar.SetNumberOfLabels(3)
    bar.SetWidth(0.08)
    text = vtk.vtkTextActor()
    text.SetInput("demsim vtk= frame, step %d: %d discs, force chains (lines: fn)" % (step, n))
    text.GetTextProperty().SetFontSize(14)
    text.GetTextProperty().SetColor(0, 0, 0)
    text.SetPosition(10, 10)
    ren = vtk.vtkRenderer()
    ren.SetBackground(1, 1, 1)
    for a in (da, ca, wa):
        ren.AddActor(a)
    ren.AddActor2D(bar)
    ren.AddActor2D(text)
    win = vtk.vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.AddRenderer(ren)
    win.SetSize(720, 720)
    ren.ResetCamera()
    win.Render()
    shot = vtk.vtkWindowToImageFilter()
    shot.SetInput(win)
    shot.Update()
    png = vtk.vtkPNGWriter()
    png.SetFileName(out)
    png.SetInputConnection(shot.GetOutputPort())
    png.Write()
    print("render_frame.py: %s step %d -> %s" % (d, step, out))


if __name__ == "__main__":
    main()
