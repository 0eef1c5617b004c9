// Decodes the binary answer of GET /api/points (little-endian): n × 3 float32 positions, n × 3
// uint8 colours, n × 3 float32 normals, n × uint32 input indices; n in X-Point-Count.

export function decode_points(buffer, count_header) {
  const n = Number(count_header);
  const expected = n * (12 + 3 + 12 + 4);
  if (!Number.isInteger(n) || n < 0 || buffer.byteLength !== expected) {
    throw new Error(`bad /api/points answer: ${buffer.byteLength} bytes for ${count_header} points`);
  }
  const view = new DataView(buffer);
  const positions = new Float32Array(3 * n);
  const colors = new Uint8Array(buffer.slice(12 * n, 15 * n));
  const normals = new Float32Array(3 * n);
  const indices = new Uint32Array(n);
  // Through a DataView: the colour block leaves the normals unaligned for a Float32Array view.
  for (let i = 0; i < 3 * n; ++i) positions[i] = view.getFloat32(4 * i, true);
  const normals_at = 15 * n;
  for (let i = 0; i < 3 * n; ++i) normals[i] = view.getFloat32(normals_at + 4 * i, true);
  const indices_at = 27 * n;
  for (let i = 0; i < n; ++i) indices[i] = view.getUint32(indices_at + 4 * i, true);
  return {count: n, positions, colors, normals, indices};
}
