decimate {in} -o out.ply --penalty lock --faces 10 -q --threads 2
