#!/usr/bin/python3
"""Where a district tileset's node is far from its leaves: vertex-to-vertex distances (numpy,
scipy) between the node t<L>_<I>_<J>.glb and the leaves t0_*.glb it covers, both ways, and how
many vertices lie beyond 0.5 ... 10 m. Needs float glbs (export --district without --draco).
An upper bound of the C++ vertex-to-surface measure; a diagnostic, not a test.

  probe_district_errors.py DIR LEVEL I J"""
import struct, json, sys, numpy as np, glob, re
from scipy.spatial import cKDTree
def read(path):
    b=open(path,'rb').read(); n=struct.unpack('<I',b[12:16])[0]
    j=json.loads(b[20:20+n]); bin_=b[20+n+8:]
    a=j['accessors'][0]; v=j['bufferViews'][a['bufferView']]
    p=np.frombuffer(bin_,dtype='<f4',count=3*a['count'],offset=v.get('byteOffset',0)).reshape(-1,3)
    return np.c_[p[:,0],-p[:,2],p[:,1]]
d=sys.argv[1]; L=int(sys.argv[2]); I=int(sys.argv[3]); J=int(sys.argv[4])
node=read(f'{d}/t{L}_{I}_{J}.glb')
leaves=[]
for f in glob.glob(f'{d}/t0_*.glb'):
    i,j=map(int,re.findall(r't0_(\d+)_(\d+)',f)[0])
    if i>>L==I and j>>L==J: leaves.append(read(f))
lv=np.vstack(leaves)
d1,i1=cKDTree(lv).query(node); d2,i2=cKDTree(node).query(lv)
print('node->leaves max %.2f at'%d1.max(), node[d1.argmax()], ' leaves->node max %.2f at'%d2.max(), lv[d2.argmax()])
print('node pts',len(node),'leaf pts',len(lv), 'node bbox',node.min(0),node.max(0))
for t in (0.5,1,2,5,10):
    print('node verts >%g m: %d   leaf verts >%g m: %d'%(t,(d1>t).sum(),t,(d2>t).sum()))
