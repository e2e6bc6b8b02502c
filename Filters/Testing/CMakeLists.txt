add_subdirectory(Cxx)
if(URBANMESH_HAVE_PYTHON)
  add_subdirectory(Python)
endif()
