# The module UrbanMesh::Filters is built (and tested, and Python-wrapped) at the top level with
# ParaView's VTK; the plugin adds its ClientServer wrapping and the server-manager XML.
paraview_add_plugin(UrbanMesh
  VERSION "${PROJECT_VERSION}"
  MODULES UrbanMesh::Filters
  SERVER_MANAGER_XML UrbanMesh.xml)
