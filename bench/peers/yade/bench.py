# Common 2D DEM benchmark, timed phase.  Yade 2023.02a (Debian 2023.02a-1).
# Same packing (LAMMPS write_data file) and protocol as lammps/in.bench:
# periodic dense packing of disks (spheres with blockedDOFs 'zXY' = 2D), area-preserving
# pure shear via Cell.velGrad = diag(-5, +5, 0) (true strain rate 5/s), dt = 2e-7 s.
# Usage: OMP_NUM_THREADS=1 yade -j1 -n -x bench.py <data file> <nsteps> [law]
#   law = cohfrict (default): CohFrictMat + Law2_ScGeom6D_CohFrictPhys_CohesionMoment
#         (linear normal/shear springs, Coulomb mu=0.5, elastic-plastic rolling moment,
#          NewtonIntegrator non-viscous damping 0.2)
#   law = viscel: ViscElMat (kn, ks, cn, cs given directly: linear spring-dashpot,
#         Coulomb mu=0.5, rolling resistance mR/mRtype=1), no NewtonIntegrator damping
import sys, time, math
from yade import *
from yade import utils

args = [a for a in sys.argv[1:]]
datafile = args[0] if len(args) > 0 else '../../data/pack_4000.data'
nsteps = int(args[1]) if len(args) > 1 else 2000
law = args[2] if len(args) > 2 else 'cohfrict'

# ---- read LAMMPS data file (id type diameter density x y z ...)
lines = open(datafile).read().split('\n')
for l in lines:
    if l.endswith('xlo xhi'): x0, x1 = map(float, l.split()[:2])
    if l.endswith('ylo yhi'): y0, y1 = map(float, l.split()[:2])
    if l.endswith(' atoms'): n = int(l.split()[0])
i0 = [k for k, l in enumerate(lines) if l.startswith('Atoms')][0] + 2
parts = [l.split() for l in lines[i0:i0 + n]]
Lx, Ly, Lz = x1 - x0, y1 - y0, 0.01

O.periodic = True
O.cell.hSize = Matrix3(Lx, 0, 0, 0, Ly, 0, 0, 0, Lz)
O.cell.homoDeform = 1      # affine remap of positions only (as LAMMPS fix deform remap x)

mu = 0.5
if law == 'cohfrict':
    # kn = 2 E R1 R2/(R1+R2) -> 1e6 N/m for R1=R2=0.75 mm ; ks = poisson*kn
    mat = O.materials.append(CohFrictMat(young=1.0e6 / 7.5e-4, poisson=0.5, density=2500.0,
                             frictionAngle=math.atan(mu), isCohesive=False,
                             momentRotationLaw=True, alphaKr=0.25, etaRoll=0.1,
                             alphaKtw=0.0, etaTwist=0.0))
    ip2 = Ip2_CohFrictMat_CohFrictMat_CohFrictPhys()
    law2 = Law2_ScGeom6D_CohFrictPhys_CohesionMoment(always_use_moment_law=True, useIncrementalForm=True)
    ig2 = Ig2_Sphere_Sphere_ScGeom6D()
    damp = 0.2
else:
    # contact values are the series combination of the two materials' values -> give 2x
    meff = 2.45e-6   # mean effective mass of the packing (kg); c = 2.5e5 * meff as LAMMPS/LIGGGHTS
    mat = O.materials.append(ViscElMat(kn=2 * 1.0e6, ks=2 * 5.0e5, cn=2 * 2.5e5 * meff,
                             cs=2 * 1.25e5 * meff, density=2500.0,
                             frictionAngle=math.atan(mu), mR=2.0e-9, mRtype=1))
    ip2 = Ip2_ViscElMat_ViscElMat_ViscElPhys()
    law2 = Law2_ScGeom_ViscElPhys_Basic()
    ig2 = Ig2_Sphere_Sphere_ScGeom()
    damp = 0.0

for p in parts:
    d = float(p[2]); x = (float(p[4]) - x0) % Lx; y = (float(p[5]) - y0) % Ly
    b = utils.sphere((x, y, 0.5 * Lz), radius=0.5 * d, material=mat)
    b.state.blockedDOFs = 'zXY'
    O.bodies.append(b)

O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb()]),
    InteractionLoop([ig2], [ip2], [law2]),
    NewtonIntegrator(damping=damp, gravity=(0, 0, 0)),
]
O.dt = 2.0e-7
O.cell.velGrad = Matrix3(-5.0, 0, 0, 0, 5.0, 0, 0, 0, 0)

def stress():
    s = utils.getStress()   # Love-Weber stress tensor (Pa, with the 3D cell volume)
    return s[0, 0] * O.cell.volume, s[1, 1] * O.cell.volume

print('BENCH start N=%d law=%s Lx=%.9g Ly=%.9g sum(sigma*V) xx,yy=%s' % (len(O.bodies), law, Lx, Ly, stress()))
O.run(1, True)    # build interactions (untimed)
t0 = time.time(); it0 = O.iter
O.run(nsteps, True)
t1 = time.time()
steps = O.iter - it0
print('BENCH done N=%d steps=%d wall=%.4f s  steps/s=%.2f  particle-steps/s=%.4g  contacts=%d  Lx=%.9g Ly=%.9g sum(sigma*V) xx,yy=%s' % (
    len(O.bodies), steps, t1 - t0, steps / (t1 - t0), len(O.bodies) * steps / (t1 - t0),
    utils.avgNumInteractions() * len(O.bodies) / 2, O.cell.hSize[0, 0], O.cell.hSize[1, 1], stress()))
