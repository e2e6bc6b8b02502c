decimate {in} -o out.ply --locked-array Locked --faces 10 -q --threads 2
decimate {in} -o out.ply --locked-array Locked --faces 10 --allow-non-manifold --no-preserve-topology -q
