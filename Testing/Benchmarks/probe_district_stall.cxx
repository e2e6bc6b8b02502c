// Diagnostic, not built by CMake: rebuilds a district quadtree (free seams) from the tiled
// pipeline's tile_<i>_<j>.ply folder and prints, per parent, the decimator's refusals
// (DecimateResult counters), the pieces (connected components: closed ones, small ones,
// boundary and non-manifold edges) of its input and output, and where its largest errors are
// (node -> leaves and leaves -> node, with the piece they lie on). Results: session 11
// "district errors" in Testing/Benchmarks/results/2026-12-20_gltf.md.
//
//   cd build-paraview && g++ -O2 -std=gnu++17 -I../Filters/Core/Web -I../Filters/Core/Common \
//     -I../Filters/Core/Decimate -I../Filters/Core/Hausdorff -isystem /usr/include/eigen3 \
//     ../Testing/Benchmarks/probe_district_stall.cxx -o probe lib/libum_web_district.a \
//     lib/libum_web.a lib/libum_decimate.a lib/libum_hausdorff.a -ldraco -lproj -lpthread
//   [NOLINK=1] [NOTOPO=1] [NONORMAL=1] ./probe TILEDIR chain|leaves [VERBOSE 1|2] [DROP]
// chain: parents from their children; leaves: from the leaves they cover (same face target).
// NOLINK/NOTOPO/NONORMAL: preventNonManifold / preserveTopology / the normal check off.
// DROP > 0: pieces whose box diagonal is below DROP x the parent's expected edge are dropped.
#include "umDistrictTileset.h"
#include "umDecimate.h"
#include "umHausdorff.h"
#include "umTriangleBVH.h"
#include <algorithm>
#include <cstdio>
#include <map>
#include <numeric>
using namespace um;
struct UF { std::vector<int> p; UF(size_t n):p(n){std::iota(p.begin(),p.end(),0);} int f(int x){while(p[x]!=x)x=p[x]=p[p[x]];return x;} void u(int a,int b){p[f(a)]=f(b);} };
static TriangleMesh weldExact(const std::vector<const TriangleMesh*>& parts){
  TriangleMesh out; std::map<std::array<double,3>,int> idx;
  for(auto*m:parts){ std::vector<int> map(m->points.size());
    for(size_t v=0;v<m->points.size();++v){ std::array<double,3> k{m->points[v].x(),m->points[v].y(),m->points[v].z()};
      auto it=idx.find(k); if(it!=idx.end()) map[v]=it->second; else { map[v]=out.points.size(); idx[k]=map[v]; out.points.push_back(m->points[v]); } }
    for(auto&t:m->triangles){ Tri w={map[t[0]],map[t[1]],map[t[2]]}; if(w[0]!=w[1]&&w[1]!=w[2]&&w[0]!=w[2]) out.triangles.push_back(w);} }
  return out; }
struct Comp { std::vector<int> compOfVert; std::vector<int> faces; std::vector<int> boundaryEdges; std::vector<double> diag; int n=0; long nonManifold=0; };
static Comp components(const TriangleMesh& m){
  UF uf(m.points.size()); for(auto&t:m.triangles){uf.u(t[0],t[1]);uf.u(t[1],t[2]);}
  Comp c; c.compOfVert.assign(m.points.size(),-1); std::map<int,int> id;
  std::vector<char> used(m.points.size(),0); for(auto&t:m.triangles) for(int k=0;k<3;++k) used[t[k]]=1;
  for(size_t v=0;v<m.points.size();++v) if(used[v]){ int r=uf.f(v); auto it=id.find(r); if(it==id.end()){ it=id.emplace(r,c.n++).first;} c.compOfVert[v]=it->second; }
  c.faces.assign(c.n,0); c.boundaryEdges.assign(c.n,0);
  std::vector<Vec3> lo(c.n,Vec3::Constant(1e300)),hi(c.n,Vec3::Constant(-1e300));
  for(size_t v=0;v<m.points.size();++v) if(c.compOfVert[v]>=0){int k=c.compOfVert[v]; lo[k]=lo[k].cwiseMin(m.points[v]); hi[k]=hi[k].cwiseMax(m.points[v]);}
  std::map<std::pair<int,int>,int> e; for(auto&t:m.triangles){ c.faces[c.compOfVert[t[0]]]++; for(int k=0;k<3;++k){int a=t[k],b=t[(k+1)%3]; e[{std::min(a,b),std::max(a,b)}]++;}}
  for(auto&x:e) { if(x.second==1) c.boundaryEdges[c.compOfVert[x.first.first]]++; if(x.second>2) c.nonManifold++; }
  c.diag.resize(c.n); for(int k=0;k<c.n;++k) c.diag[k]=(hi[k]-lo[k]).norm();
  return c; }
static void describe(const char* what,const TriangleMesh& m){
  Comp c=components(m); int closed=0, small=0; long smallFaces=0, closedFaces=0; long bnd=0; int tiny=0; long tinyFaces=0;
  for(int k=0;k<c.n;++k){ if(c.boundaryEdges[k]==0){closed++;closedFaces+=c.faces[k];} bnd+=c.boundaryEdges[k]; if(c.faces[k]<=20){small++;smallFaces+=c.faces[k];} if(c.diag[k]<2){tiny++;tinyFaces+=c.faces[k];} }
  std::vector<int> f=c.faces; std::sort(f.rbegin(),f.rend());
  printf("  %s: %ld nm edges, %zu faces, %d comps (%d closed, %ld faces), %d comps<=20 faces (%ld faces), %d comps diag<2m (%ld faces), %ld boundary edges; largest comps:",what,c.nonManifold,m.triangles.size(),c.n,closed,closedFaces,small,smallFaces,tiny,tinyFaces,bnd);
  for(int k=0;k<std::min<int>(5,f.size());++k) printf(" %d",f[k]); printf("\n"); }
// How far the farthest vertex of m lies outside the axis-aligned box of ref (0: inside).
static double outsideBox(const TriangleMesh& m,const TriangleMesh& ref){
  Vec3 lo=Vec3::Constant(1e300),hi=Vec3::Constant(-1e300); for(auto&p:ref.points){lo=lo.cwiseMin(p);hi=hi.cwiseMax(p);}
  double worst=0; for(auto&p:m.points){ Vec3 o=(lo-p).cwiseMax(p-hi).cwiseMax(Vec3::Zero()); worst=std::max(worst,o.norm()); } return worst; }
static void dumpPly(const TriangleMesh& m,const std::string& path){
  FILE*f=fopen(path.c_str(),"wb"); fprintf(f,"ply\nformat binary_little_endian 1.0\nelement vertex %zu\nproperty double x\nproperty double y\nproperty double z\nelement face %zu\nproperty list uchar int vertex_indices\nend_header\n",m.points.size(),m.triangles.size());
  for(auto&p:m.points){double d[3]={p.x(),p.y(),p.z()}; fwrite(d,8,3,f);} for(auto&t:m.triangles){unsigned char n=3; fwrite(&n,1,1,f); int i[3]={t[0],t[1],t[2]}; fwrite(i,4,3,f);} fclose(f); }
int main(int argc,char**argv){
  std::string dir=argv[1]; std::string mode=argc>2?argv[2]:"chain"; int verbose=argc>3?atoi(argv[3]):1; double dropK=argc>4?atof(argv[4]):0;
  auto leaves=readDistrictTiles(dir);
  int maxCell=0; for(auto&l:leaves) maxCell=std::max({maxCell,l.i,l.j});
  int levels=1; while((1<<(levels-1))<=maxCell) ++levels;
  struct N{int i,j; TriangleMesh mesh; std::vector<size_t> leaves;};
  std::vector<N> below; for(size_t k=0;k<leaves.size();++k) below.push_back({leaves[k].i,leaves[k].j,leaves[k].mesh,{k}});
  DistanceOptions dopt; dopt.threads=2;
  for(int L=1;L<levels;++L){
    std::map<std::pair<int,int>,std::vector<size_t>> groups; for(size_t c=0;c<below.size();++c) groups[{below[c].i>>1,below[c].j>>1}].push_back(c);
    std::vector<N> nodes; double lmax=0, lout=0; size_t lf=0, lc=0;
    for(auto&g:groups){ N n{g.first.first,g.first.second,{},{}}; std::vector<const TriangleMesh*> parts, lp; size_t childFaces=0;
      for(size_t c:g.second){ parts.push_back(&below[c].mesh); childFaces+=below[c].mesh.triangles.size(); n.leaves.insert(n.leaves.end(),below[c].leaves.begin(),below[c].leaves.end()); }
      for(size_t l:n.leaves) lp.push_back(&leaves[l].mesh);
      TriangleMesh leafUnion=weldExact(lp);
      TriangleMesh merged = mode=="leaves" ? leafUnion : weldExact(parts);
      DecimateOptions d; d.threads=2; if(getenv("NOLINK")) d.preventNonManifold=false; if(getenv("NOTOPO")) d.preserveTopology=false; if(getenv("NONORMAL")) d.maxNormalDeviationDeg=0; d.targetFaces=llround(0.25*childFaces);
      if(dropK>0){ double A=0; for(auto&t:merged.triangles) A+=0.5*(merged.points[t[1]]-merged.points[t[0]]).cross(merged.points[t[2]]-merged.points[t[0]]).norm();
        double e=std::sqrt(4*A/(std::sqrt(3.0)*d.targetFaces)); Comp c=components(merged); TriangleMesh kept; kept.points=merged.points; size_t dropped=0;
        for(auto&t:merged.triangles){ int k=c.compOfVert[t[0]]; if(c.diag[k]<dropK*e){++dropped; continue;} kept.triangles.push_back(t);} 
        printf("  drop: edge %.2f thr %.2f dropped %zu faces\n",e,dropK*e,dropped); merged=kept; }
      if(const char* dump=getenv("DUMP")){ char want[64]; snprintf(want,sizeof want,"%d,%d,%d",L,n.i,n.j); if(want==std::string(dump)) dumpPly(merged,"dump_"+std::to_string(L)+"_"+std::to_string(n.i)+"_"+std::to_string(n.j)+".ply"); }
      auto r=decimate(merged,d); n.mesh=r.mesh; const double outside=outsideBox(n.mesh,merged); lout=std::max(lout,outside);
      TriangleBVH bvh(leafUnion,4,2);
      auto to=oneSidedDistance(n.mesh,bvh,dopt); auto from=oneSidedDistance(leafUnion,n.mesh,dopt);
      double err=std::max(to.stats.max,from.stats.max); lmax=std::max(lmax,err); lf+=n.mesh.triangles.size(); lc+=childFaces;
      printf("L%d (%d,%d) %zu leaves: %zu -> %zu (target %lld) notReached=%d link=%zu topo=%zu normal=%zu quality=%zu valence=%zu line=%zu released=%d refresh=%d | err to %.2f from %.2f | outside input box %.2f\n",
        L,n.i,n.j,n.leaves.size(),merged.triangles.size(),n.mesh.triangles.size(),(long long)d.targetFaces,r.targetNotReached,r.rejectedLink,r.rejectedTopology,r.rejectedNormal,r.rejectedQuality,r.rejectedValence,r.rejectedLine,r.linesReleased,r.refreshPasses,to.stats.max,from.stats.max,outside);
      if(verbose>=2){ describe("in ",merged); describe("out",n.mesh);
        Comp co=components(n.mesh); Comp cl=components(leafUnion);
        // worst node vertices
        std::vector<size_t> ord(to.vertexSamples); std::iota(ord.begin(),ord.end(),0); std::sort(ord.begin(),ord.end(),[&](size_t a,size_t b){return to.distances[a]>to.distances[b];});
        for(int k=0;k<3&&k<(int)ord.size();++k){ size_t v=ord[k]; int cc=co.compOfVert[v]; printf("    node->leaves %.2f at (%.1f %.1f %.1f) comp faces %d diag %.1f bnd %d\n",to.distances[v],n.mesh.points[v].x(),n.mesh.points[v].y(),n.mesh.points[v].z(),cc>=0?co.faces[cc]:-1,cc>=0?co.diag[cc]:-1,cc>=0?co.boundaryEdges[cc]:-1);}
        std::vector<size_t> o2(from.vertexSamples); std::iota(o2.begin(),o2.end(),0); std::sort(o2.begin(),o2.end(),[&](size_t a,size_t b){return from.distances[a]>from.distances[b];});
        for(int k=0;k<3&&k<(int)o2.size();++k){ size_t v=o2[k]; int cc=cl.compOfVert[v]; printf("    leaves->node %.2f at (%.1f %.1f %.1f) leaf comp faces %d diag %.1f\n",from.distances[v],leafUnion.points[v].x(),leafUnion.points[v].y(),leafUnion.points[v].z(),cc>=0?cl.faces[cc]:-1,cc>=0?cl.diag[cc]:-1);}
        int c1=0,c5=0; for(size_t v=0;v<to.vertexSamples;++v){c1+=to.distances[v]>1; c5+=to.distances[v]>5;} int f1=0,f5=0; for(size_t v=0;v<from.vertexSamples;++v){f1+=from.distances[v]>1; f5+=from.distances[v]>5;}
        printf("    node verts >1m %d >5m %d; leaf verts >1m %d >5m %d\n",c1,c5,f1,f5);
      }
      nodes.push_back(std::move(n)); }
    printf("== level %d: faces %zu / %zu = %.3f, max err %.2f, max outside input box %.2f\n",L,lf,lc,double(lf)/lc,lmax,lout); fflush(stdout);
    below=std::move(nodes); }
}
