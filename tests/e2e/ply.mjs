// Just enough PLY for the replay check: the header's lines, the vertex count and the bytes after
// the header.

import fs from 'node:fs';

export function read_ply(file) {
  const bytes = fs.readFileSync(file);
  const marker = Buffer.from('end_header\n');
  const end = bytes.indexOf(marker);
  if (bytes.subarray(0, 4).toString('latin1') !== 'ply\n' || end < 0) throw new Error(`${file} is not a PLY`);
  const header = bytes.subarray(0, end).toString('latin1').split('\n').filter((l) => l.length > 0);
  const vertex = header.find((l) => l.startsWith('element vertex '));
  if (!vertex) throw new Error(`${file} has no vertex element`);
  return {
    header,
    // Comments may name the command or the time; the data lines must match.
    data_header: header.filter((l) => !l.startsWith('comment ') && !l.startsWith('obj_info ')),
    vertices: Number(vertex.split(' ')[2]),
    body: bytes.subarray(end + marker.length),
  };
}
