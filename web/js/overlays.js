// Shapes drawn over the cloud: a ring around each hole, a marker at each candidate centre, the
// curve being drawn.

import * as THREE from 'three';

/// Two unit vectors spanning the plane normal to `n`.
export function plane_basis(n) {
  const w = new THREE.Vector3(...n).normalize();
  const helper = Math.abs(w.x) < 0.9 ? new THREE.Vector3(1, 0, 0) : new THREE.Vector3(0, 1, 0);
  const u = new THREE.Vector3().crossVectors(helper, w).normalize();
  const v = new THREE.Vector3().crossVectors(w, u);
  return {u, v, w};
}

/// A circle of `radius` about `center` in the plane normal to `normal`.
export function ring(center, normal, radius, color, segments = 64) {
  const {u, v} = plane_basis(normal);
  const c = new THREE.Vector3(...center);
  const points = [];
  for (let i = 0; i < segments; ++i) {
    const a = (2 * Math.PI * i) / segments;
    points.push(c.clone().addScaledVector(u, radius * Math.cos(a)).addScaledVector(v, radius * Math.sin(a)));
  }
  const geometry = new THREE.BufferGeometry().setFromPoints(points);
  const line = new THREE.LineLoop(geometry, new THREE.LineBasicMaterial({color}));
  line.renderOrder = 2;
  return line;
}

/// Rings of every hole (the current one in its own colour).
export function hole_rings(holes, current_id, colors) {
  const group = new THREE.Group();
  for (const hole of holes) {
    const current = hole.id === current_id;
    group.add(ring(hole.center, hole.normal, hole.radius * (current ? 1.08 : 1.0),
                   current ? colors.rim_current : colors.ring));
  }
  return group;
}

/// A sphere at each candidate centre; the picked one larger, opaque and ringed by its context
/// disc (the patch it copies), in the plane normal to normal_of(candidate).
export function candidate_markers(candidates, picked_rank, size, color, picked_color,
                                  context_radius, normal_of) {
  const group = new THREE.Group();
  const sphere = new THREE.SphereGeometry(1, 16, 12);
  for (const c of candidates) {
    const picked = c.rank === picked_rank;
    const material = new THREE.MeshBasicMaterial({
      color: picked ? picked_color : color,
      transparent: !picked,
      opacity: picked ? 1.0 : 0.7,
      depthTest: false,
    });
    const mesh = new THREE.Mesh(sphere, material);
    mesh.scale.setScalar(picked ? 1.8 * size : size);
    mesh.position.set(...c.center);
    mesh.renderOrder = 3;
    mesh.userData.rank = c.rank;
    group.add(mesh);
    if (picked && context_radius > 0) group.add(ring(c.center, normal_of(c), context_radius, picked_color));
  }
  return group;
}

/// The curve being drawn: its points and the polyline through them (closed when `closed`).
export function curve_shape(points, closed, color, seed, seed_color, size) {
  const group = new THREE.Group();
  if (points.length > 0) {
    const vectors = points.map((p) => new THREE.Vector3(...p));
    const geometry = new THREE.BufferGeometry().setFromPoints(vectors);
    const material = new THREE.LineBasicMaterial({color, depthTest: false});
    const line = closed ? new THREE.LineLoop(geometry, material) : new THREE.Line(geometry, material);
    line.renderOrder = 4;
    group.add(line);
    const dots = new THREE.Points(geometry.clone(),
                                  new THREE.PointsMaterial({color, size: 2.5 * size, depthTest: false}));
    dots.renderOrder = 4;
    group.add(dots);
  }
  if (seed) {
    const geometry = new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(...seed)]);
    const dot = new THREE.Points(geometry,
                                 new THREE.PointsMaterial({color: seed_color, size: 4 * size, depthTest: false}));
    dot.renderOrder = 4;
    group.add(dot);
  }
  return group;
}
