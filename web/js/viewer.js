// The 3-D view: the cloud as Points in its colours, overlays (hole rims, selection, curve,
// candidates, filled points, the patch preview), orbit/pan/zoom, and picking of input points by
// raycasting the displayed points. Renders on demand (no animation loop), so a million points
// cost nothing while the view is still.

import * as THREE from 'three';
import {OrbitControls} from 'three/addons/controls/OrbitControls.js';

// Colours of the overlays (the cloud keeps its own).
export const COLORS = {
  rim: 0xff3b30,
  rim_current: 0xffd60a,
  ring: 0xff9f0a,
  selection: 0x30d158,
  curve: 0x64d2ff,
  seed: 0xffffff,
  geometry_candidate: 0x0a84ff,
  color_candidate: 0xbf5af2,
  picked: 0xffd60a,
  added: null,  // filled points keep the colours the fill gave them
};

function points_material(size, color) {
  const material = new THREE.PointsMaterial({size, sizeAttenuation: true});
  if (color === null) {
    material.vertexColors = true;
  } else {
    material.color.setHex(color);
  }
  return material;
}

/// Points from a flat [x,y,z,...] array and optional flat [r,g,b,...] 0–255 colours.
export function make_points(positions, colors, size, color = null) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(Float32Array.from(positions), 3));
  const use_vertex_colors = color === null && colors && colors.length === positions.length;
  if (use_vertex_colors) {
    geometry.setAttribute('color', new THREE.BufferAttribute(Uint8Array.from(colors), 3, true));
  }
  geometry.computeBoundingSphere();
  return new THREE.Points(geometry,
                          points_material(size, use_vertex_colors ? null : (color ?? 0xcccccc)));
}

function dispose(object) {
  object.traverse((o) => {
    if (o.geometry) o.geometry.dispose();
    if (o.material) o.material.dispose();
  });
}

export class Viewer {
  constructor(container) {
    // Bytes in the file are sRGB already: show them as they are.
    THREE.ColorManagement.enabled = false;
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({antialias: false, preserveDrawingBuffer: true});
    this.renderer.outputColorSpace = THREE.LinearSRGBColorSpace;
    this.renderer.setPixelRatio(window.devicePixelRatio);
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0x1b1d22);
    this.camera = new THREE.PerspectiveCamera(40, 1, 0.01, 1000);
    this.orbit = new OrbitControls(this.camera, this.renderer.domElement);
    this.orbit.addEventListener('change', () => this.request_render());
    this.layers = new Map();  // name → Object3D
    this.cloud = null;
    this.raycaster = new THREE.Raycaster();
    this.render_pending = false;
    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
  }

  resize() {
    const w = Math.max(1, this.container.clientWidth);
    const h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.request_render();
  }

  request_render() {
    if (this.render_pending) return;
    this.render_pending = true;
    requestAnimationFrame(() => {
      this.render_pending = false;
      this.renderer.render(this.scene, this.camera);
    });
  }

  /// Shows the decoded /api/points answer; `spacing` is the cloud's, `total` its point count;
  /// `frame` points the camera at it (the first time).
  set_cloud(points, spacing, total, frame) {
    if (this.cloud) {
      this.scene.remove(this.cloud.object);
      dispose(this.cloud.object);
    }
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(points.positions, 3));
    geometry.setAttribute('color', new THREE.BufferAttribute(points.colors, 3, true));
    geometry.computeBoundingSphere();
    // A subsample is sparser: grow the splats so the surface still looks closed.
    const display_spacing = spacing * Math.sqrt(Math.max(1, total / Math.max(1, points.count)));
    const object = new THREE.Points(geometry, points_material(1.4 * display_spacing, null));
    this.scene.add(object);
    const input_to_display = new Int32Array(total).fill(-1);
    for (let i = 0; i < points.count; ++i) input_to_display[points.indices[i]] = i;
    this.cloud = {object, points, spacing, display_spacing, input_to_display};
    this.raycaster.params.Points.threshold = 0.75 * display_spacing;
    if (frame) this.frame_view();
    this.request_render();
  }

  /// Looks down −z (scanners mostly look along z) at the displayed points' bounding box, from
  /// far enough that the box fits the view.
  frame_view() {
    const box = new THREE.Box3().setFromBufferAttribute(this.cloud.object.geometry.getAttribute('position'));
    const c = box.getCenter(new THREE.Vector3());
    const half = box.getSize(new THREE.Vector3()).multiplyScalar(0.5);
    const tan_v = Math.tan(THREE.MathUtils.degToRad(this.camera.fov / 2));
    const tan_h = tan_v * this.camera.aspect;
    const distance = 1.15 * Math.max(half.x / tan_h, half.y / tan_v, 1e-6) + half.z;
    const size = Math.max(half.length(), 1e-6);
    this.camera.near = size / 100;
    this.camera.far = (distance + size) * 10;
    this.camera.position.set(c.x, c.y, c.z + distance);
    this.camera.up.set(0, 1, 0);
    this.camera.updateProjectionMatrix();
    this.orbit.target.copy(c);
    this.orbit.update();
    this.request_render();
  }

  /// Position of input point `index` when it is displayed, else null.
  position_of(index) {
    if (!this.cloud || index < 0 || index >= this.cloud.input_to_display.length) return null;
    const d = this.cloud.input_to_display[index];
    if (d < 0) return null;
    const p = this.cloud.points.positions;
    return [p[3 * d], p[3 * d + 1], p[3 * d + 2]];
  }

  /// Normal of input point `index` when it is displayed and has one, else null.
  normal_of(index) {
    if (!this.cloud || index < 0 || index >= this.cloud.input_to_display.length) return null;
    const d = this.cloud.input_to_display[index];
    if (d < 0) return null;
    const n = this.cloud.points.normals;
    const v = [n[3 * d], n[3 * d + 1], n[3 * d + 2]];
    return Math.hypot(...v) > 0.5 ? v : null;
  }

  /// Flat positions of those of `indices` that are displayed.
  positions_of(indices) {
    const out = [];
    for (const index of indices) {
      const p = this.position_of(index);
      if (p) out.push(p[0], p[1], p[2]);
    }
    return out;
  }

  /// Replaces the overlay `name` by `object` (null removes it).
  set_layer(name, object) {
    const old = this.layers.get(name);
    if (old) {
      this.scene.remove(old);
      dispose(old);
      this.layers.delete(name);
    }
    if (object) {
      object.name = name;
      this.layers.set(name, object);
      this.scene.add(object);
    }
    this.request_render();
  }

  layer(name) { return this.layers.get(name) ?? null; }

  /// Overlay of the displayed points among `indices`, in one colour, drawn over the cloud.
  highlight(name, indices, color, size_factor = 1.6) {
    const positions = this.positions_of(indices);
    if (positions.length === 0) {
      this.set_layer(name, null);
      return;
    }
    const object = make_points(positions, null, size_factor * this.cloud.display_spacing, color);
    object.renderOrder = 1;
    this.set_layer(name, object);
  }

  /// The input point under the pixel (x, y) of the canvas (CSS pixels), or null:
  /// {index, position: [x,y,z]}.
  pick(x, y) {
    if (!this.cloud) return null;
    const rect = this.renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(((x - rect.left) / rect.width) * 2 - 1,
                                  -((y - rect.top) / rect.height) * 2 + 1);
    this.raycaster.setFromCamera(ndc, this.camera);
    const hits = this.raycaster.intersectObject(this.cloud.object, false);
    if (hits.length === 0) return null;
    // Among the points within the threshold of the ray, the one nearest the ray in the front
    // layer: hits are sorted by depth; keep those within one spacing of the first.
    const front = hits[0].distance;
    let best = hits[0];
    for (const hit of hits) {
      if (hit.distance > front + this.cloud.display_spacing) break;
      if (hit.distanceToRay < best.distanceToRay) best = hit;
    }
    const d = best.index;
    const p = this.cloud.points.positions;
    return {index: this.cloud.points.indices[d], position: [p[3 * d], p[3 * d + 1], p[3 * d + 2]]};
  }

  /// Canvas-relative CSS pixel of world point p (for tests and labels), or null when behind.
  screen_of(p) {
    const v = new THREE.Vector3(...p).project(this.camera);
    if (v.z < -1 || v.z > 1) return null;
    const rect = this.renderer.domElement.getBoundingClientRect();
    return {x: rect.left + ((v.x + 1) / 2) * rect.width, y: rect.top + ((1 - v.y) / 2) * rect.height};
  }
}
