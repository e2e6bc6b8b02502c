# urbanmesh command-line tool
