"""Mesh files through VTK's readers for the benchmark and evaluation scripts (one copy of what
each script had written again). VTK is imported on first use, so that a script can choose its
VTK (pvpython, /usr/bin/python3) before.

    import um_vtk_io
    mesh = um_vtk_io.read_ply("in.ply")   # vtkPolyData, detached from the reader
"""


def _read(reader, path):
    from vtkmodules.vtkCommonDataModel import vtkPolyData

    reader.SetFileName(path)
    reader.Update()
    out = vtkPolyData()
    out.ShallowCopy(reader.GetOutput())
    return out


def read_ply(path):
    """The PLY file as vtkPolyData (vtkPLYReader)."""
    from vtkmodules.vtkIOPLY import vtkPLYReader

    return _read(vtkPLYReader(), path)


def read_vtp(path):
    """The VTK XML PolyData file as vtkPolyData (vtkXMLPolyDataReader)."""
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

    return _read(vtkXMLPolyDataReader(), path)
