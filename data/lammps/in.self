# A disc (r = 1.05) in a 4 x 2 periodic box touches its own image across y,
# and a second disc; spun so that the contacts carry tangential forces.
# Same dump lines as in.discs; read with
#   cellify self.atoms --contacts self.contacts -o cells
dimension       2
units           lj
atom_style      sphere
boundary        p p p
newton          on
comm_modify     vel yes cutoff 3.0
region          box block 0 4 0 2 -0.5 0.5
create_box      1 box
create_atoms    1 single 0.5 1.0 0.0
create_atoms    1 single 2.0 1.0 0.0
set             atom 1 diameter 2.1
set             atom 2 diameter 1.0
set             group all density 1.0
set             atom 1 omega 0.0 0.0 2.0
pair_style      gran/hooke/history 1000.0 NULL 50.0 NULL 0.5 0
pair_coeff      * *
neighbor        0.2 bin
fix             move all nve/sphere disc
fix             flat all enforce2d
timestep        0.0001
run             20
compute         pa all property/local patom1 patom2 cutoff radius
compute         pl all pair/local fx fy p1 p2 cutoff radius
dump            atoms all custom 1 self.atoms id type x y z radius vx vy omegaz fx fy
dump_modify     atoms format float %.17g
dump            contacts all local 1 self.contacts c_pa[1] c_pa[2] c_pl[1] c_pl[2] c_pl[3] c_pl[4]
dump_modify     contacts format float %.17g
run             0
