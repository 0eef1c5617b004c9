// The hole's frame (u, v, w) in which PatchAdjustment is expressed, recovered from the server's
// placements when /api/preview does not send it: the adjustment is composed after the alignment
// (placed = A · aligned), and a pure move by (1, 0, 0) in the frame is the world translation u,
// so the difference of the placements' translations with translate = e_u and with the identity
// is u; likewise v; w = u × v (the frame is right-handed). The turn axis and the mirror plane
// pass through the frame origin, which lies on the hole's axis (the origin is the hole centre
// projected along w), so the hole centre serves as origin.

function translation_of(transform) { return [transform[3], transform[7], transform[11]]; }

function sub(a, b) { return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]; }

function cross(a, b) {
  return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
}

function normalized(a) {
  const n = Math.hypot(...a);
  if (!(n > 1e-6)) throw new Error('the server\'s placements give no hole frame');
  return a.map((x) => x / n);
}

/// @param api     the API (js/api.js)
/// @param choice  a choice for the hole (its geometry source is kept, its adjustment replaced)
/// @param hole    the hole of /api/holes
/// @returns {origin, u, v, w}
export async function frame_of_preview(api, choice, hole) {
  const probe = (translate) => {
    const c = structuredClone(choice);
    c.geometry.adjust = {mirror: false, rotate_degrees: 0, translate};
    return api.preview(c);
  };
  const base = await probe([0, 0, 0]);
  if (base.frame) return base.frame;
  const along_u = await probe([1, 0, 0]);
  const along_v = await probe([0, 1, 0]);
  const t0 = translation_of(base.transform);
  const u = normalized(sub(translation_of(along_u.transform), t0));
  const v = normalized(sub(translation_of(along_v.transform), t0));
  return {origin: hole.center, u, v, w: cross(u, v)};
}
