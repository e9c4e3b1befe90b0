// Third-party reader for the interop tests: loads a LAS or PCD file with loaders.gl
// (@loaders.gl/las, @loaders.gl/pcd) and prints "count=N" and the first point "x0=.. y0=.. z0=..".
// Run with NODE_PATH set to the global node_modules (npm root -g).
import {createRequire} from 'module';
import {readFileSync} from 'fs';
const require = createRequire(process.env.NODE_PATH.split(':')[0] + '/');
const {parse} = require('@loaders.gl/core');
const path = process.argv[2];
const loader = path.endsWith('.pcd') ? require('@loaders.gl/pcd').PCDLoader
                                      : require('@loaders.gl/las').LASLoader;
const bytes = readFileSync(path);
const data = await parse(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.length),
                         loader, {worker: false, las: {shape: 'mesh'}});
const pos = data.attributes.POSITION.value;
const n = pos.length / 3;
console.log(`count=${n}`);
console.log(`x0=${pos[0]} y0=${pos[1]} z0=${pos[2]}`);
