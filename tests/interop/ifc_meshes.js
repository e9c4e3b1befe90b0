// Loads an IFC file with npm's web-ifc (the geometry referee of docs/ifc.md) and prints, per
// element of the given types, one line: TYPE expressID triangles volume minX minY minZ maxX
// maxY maxZ, in the file's own frame (web-ifc's y-up output turned back to z-up) and in
// metres (web-ifc applies the file's length unit). Elements without triangles are left out.
// Usage: node ifc_meshes.js FILE.ifc
const fs = require('fs');
const WebIFC = require('web-ifc');

function meshStats(api, model, id) {
  const flat = api.GetFlatMesh(model, id);
  let triangles = 0, volume = 0;
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (let g = 0; g < flat.geometries.size(); ++g) {
    const placed = flat.geometries.get(g);
    const geom = api.GetGeometry(model, placed.geometryExpressID);
    const v = api.GetVertexArray(geom.GetVertexData(), geom.GetVertexDataSize());
    const ix = api.GetIndexArray(geom.GetIndexData(), geom.GetIndexDataSize());
    const m = placed.flatTransformation;  // column-major 4x4
    const at = (k) => {
      const x = v[6 * k], y = v[6 * k + 1], z = v[6 * k + 2];
      const p = [m[0] * x + m[4] * y + m[8] * z + m[12], m[1] * x + m[5] * y + m[9] * z + m[13],
                 m[2] * x + m[6] * y + m[10] * z + m[14]];
      return [p[0], -p[2], p[1]];  // y-up -> z-up
    };
    for (let t = 0; t + 2 < ix.length; t += 3) {
      const a = at(ix[t]), b = at(ix[t + 1]), c = at(ix[t + 2]);
      for (const p of [a, b, c]) {
        for (let d = 0; d < 3; ++d) { lo[d] = Math.min(lo[d], p[d]); hi[d] = Math.max(hi[d], p[d]); }
      }
      volume += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                 a[2] * (b[0] * c[1] - b[1] * c[0])) / 6;
      ++triangles;
    }
    geom.delete();
  }
  return {triangles, volume, lo, hi};
}

(async () => {
  const api = new WebIFC.IfcAPI();
  await api.Init();
  const model = api.OpenModel(new Uint8Array(fs.readFileSync(process.argv[2])));
  for (const [name, type] of [['IFCWALL', WebIFC.IFCWALL],
                              ['IFCWALLSTANDARDCASE', WebIFC.IFCWALLSTANDARDCASE],
                              ['IFCSLAB', WebIFC.IFCSLAB],
                              ['IFCCOLUMN', WebIFC.IFCCOLUMN], ['IFCDOOR', WebIFC.IFCDOOR],
                              ['IFCWINDOW', WebIFC.IFCWINDOW], ['IFCSPACE', WebIFC.IFCSPACE],
                              ['IFCFOOTING', WebIFC.IFCFOOTING],
                              ['IFCSTAIRFLIGHT', WebIFC.IFCSTAIRFLIGHT],
                              ['IFCMEMBER', WebIFC.IFCMEMBER], ['IFCPLATE', WebIFC.IFCPLATE]]) {
    const ids = api.GetLineIDsWithType(model, type);
    for (let i = 0; i < ids.size(); ++i) {
      const id = ids.get(i);
      const s = meshStats(api, model, id);
      if (s.triangles === 0) continue;  // no body of its own (a window made of parts)
      console.log(name, id, s.triangles, s.volume.toFixed(6), ...s.lo.map(x => x.toFixed(6)),
                  ...s.hi.map(x => x.toFixed(6)));
    }
  }
  api.CloseModel(model);
})().catch(e => { console.error('web-ifc: ' + e.message); process.exit(1); });
