// Reads an Entwine Point Tile folder with outside code only, and prints what it found as
// JSON: the hierarchy through copc.js (Ept.Hierarchy.parse, following -1 pages) and every
// binary tile through Potree's own EPT decoder (potree-core 1.0.7's EptBinaryDecoderWorker,
// run as the web worker it is, in a node vm context), with the node cube Potree computes
// (PointCloudEptGeometry's EptKey.step halves the ept.json bounds per level).
// Usage: node ept_read.js EPT_DIR   (NODE_PATH = npm root -g)
'use strict';
const fs = require('fs');
const path = require('path');
const vm = require('vm');
const { Ept } = require('copc');

const dir = process.argv[2];
const info = JSON.parse(fs.readFileSync(path.join(dir, 'ept.json'), 'utf8'));
const workerFile = path.join(path.dirname(require.resolve('potree-core/package.json')),
                             'source', 'workers', 'EptBinaryDecoderWorker.js');
const workerSource = fs.readFileSync(workerFile, 'utf8');

// The hierarchy: copc.js parses each page; -1 entries are pages of their own.
const nodes = {};
const pending = ['0-0-0-0'];
while (pending.length) {
  const page = pending.shift();
  const json = JSON.parse(fs.readFileSync(path.join(dir, 'ept-hierarchy', page + '.json'), 'utf8'));
  const sub = Ept.Hierarchy.parse(json);
  for (const [key, node] of Object.entries(sub.nodes)) nodes[key] = node.pointCount;
  for (const key of Object.keys(sub.pages)) if (key !== page) pending.push(key);
}

const dim = (n) => info.schema.find((d) => d.name === n);
const scale = { x: dim('X').scale || 1, y: dim('Y').scale || 1, z: dim('Z').scale || 1 };
const offset = { x: dim('X').offset || 0, y: dim('Y').offset || 0, z: dim('Z').offset || 0 };
const b = info.bounds;

// Potree's node cube: the root bounds halved d times, stepped by the key's bits.
function nodeMin(key) {
  const [d, x, y, z] = key.split('-').map(Number);
  const size = [0, 1, 2].map((a) => (b[a + 3] - b[a]) / Math.pow(2, d));
  return [b[0] + x * size[0], b[1] + y * size[1], b[2] + z * size[2]];
}

function decode(buffer, mins) {
  let out = null;
  const sandbox = { postMessage: (m) => { out = m; }, Math, Number, JSON, DataView, ArrayBuffer,
                    Float32Array, Uint8Array, Uint16Array, Uint32Array, Error };
  vm.createContext(sandbox);
  vm.runInContext(workerSource, sandbox);
  sandbox.onmessage({ data: { buffer, schema: info.schema, scale, offset, mins } });
  return out;
}

let hierarchyPoints = 0, decodedPoints = 0, colour = false;
const min = [Infinity, Infinity, Infinity], max = [-Infinity, -Infinity, -Infinity];
for (const [key, count] of Object.entries(nodes)) {
  hierarchyPoints += count;
  const file = fs.readFileSync(path.join(dir, 'ept-data', key + '.bin'));
  const buffer = file.buffer.slice(file.byteOffset, file.byteOffset + file.length);
  const mins = nodeMin(key);
  const m = decode(buffer, mins);
  if (m.numPoints !== count) throw new Error(key + ': decoded ' + m.numPoints + ' of ' + count);
  decodedPoints += m.numPoints;
  colour = colour || !!m.color;
  for (let a = 0; a < 3; ++a) {
    min[a] = Math.min(min[a], m.tightBoundingBox.min[a] + mins[a]);
    max[a] = Math.max(max[a], m.tightBoundingBox.max[a] + mins[a]);
  }
}
console.log(JSON.stringify({ points: info.points, nodes: Object.keys(nodes).length, hierarchyPoints,
                             decodedPoints, min, max, colour, span: info.span,
                             version: info.version, dataType: info.dataType }));
