// One-off: the npm packages' {positions, cells} meshes to OBJ (1-based faces).
// Regenerate with: npm install bunny@1.0.1 teapot@1.0.0 && node scripts/npm-meshes-to-obj.js (writes into the current folder).
const fs = require('fs');
for (const [name, mod] of [['bunny', require('bunny')], ['teapot', require('teapot')]]) {
  const lines = [`# ${name}: converted from the npm package '${name}' (positions + cells) for brt`];
  for (const p of mod.positions) lines.push(`v ${p[0]} ${p[1]} ${p[2]}`);
  for (const c of mod.cells) lines.push(`f ${c.map(i => i + 1).join(' ')}`);
  fs.writeFileSync(`${name}.obj`, lines.join('\n') + '\n');
  console.log(name, mod.positions.length, 'vertices', mod.cells.length, 'faces');
}
