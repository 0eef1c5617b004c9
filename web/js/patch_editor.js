// The copied patch after the automatic alignment, drawn in place and moved by the user before it
// is glued (paper §6.1). The adjustment lives in the hole's frame F (origin on the hole's axis,
// w along its normal), as PatchAdjustment in include/scanmend/fill/hole_choice.h:
//   l ↦ Rot_w(rotate_degrees) · M · l + translate,   M = diag(1, −1, 1) when mirrored.
// Scene graph: frame node (matrix F) → pivot (position = translate, turn about its z = w) →
// patch points in pivot coordinates. The on-screen handles (TransformControls) move the pivot,
// restricted to translation and to the turn about w; the keys step the same pose.

import * as THREE from 'three';
import {TransformControls} from 'three/addons/controls/TransformControls.js';

import {make_points} from './viewer.js';

export function identity_adjust() {
  return {mirror: false, rotate_degrees: 0, translate: [0, 0, 0]};
}

export class PatchEditor {
  /// @param viewer     the Viewer
  /// @param on_change  called with the new adjustment {translate, rotate_degrees} (mirror is
  ///                   the caller's) when the user releases a handle
  constructor(viewer, on_change) {
    this.viewer = viewer;
    this.frame_node = new THREE.Object3D();
    this.frame_node.matrixAutoUpdate = false;
    this.pivot = new THREE.Object3D();
    this.frame_node.add(this.pivot);
    this.frame_node.visible = false;
    viewer.scene.add(this.frame_node);
    this.patch = null;
    this.controls = new TransformControls(viewer.camera, viewer.renderer.domElement);
    this.controls.setSpace('local');
    this.controls.size = 0.7;
    this.controls.addEventListener('change', () => viewer.request_render());
    this.controls.addEventListener('dragging-changed', (e) => {
      viewer.orbit.enabled = !e.value;
      if (!e.value) on_change(this.adjust_of_pose());
    });
    this.helper = this.controls.getHelper();
    this.helper.visible = false;
    viewer.scene.add(this.helper);
    this.set_mode('translate');
  }

  get dragging() { return this.controls.dragging; }

  /// 'translate' (along u, v, w) or 'rotate' (about w only).
  set_mode(mode) {
    this.mode = mode;
    this.controls.setMode(mode);
    const rotate = mode === 'rotate';
    this.controls.showX = !rotate;
    this.controls.showY = !rotate;
    this.controls.showZ = true;
    this.viewer.request_render();
  }

  /// frame = {origin: [x,y,z], u, v, w}; size = the handles' scale in world units.
  set_frame(frame) {
    const u = new THREE.Vector3(...frame.u);
    const v = new THREE.Vector3(...frame.v);
    const w = new THREE.Vector3(...frame.w);
    this.frame_node.matrix.makeBasis(u, v, w).setPosition(...frame.origin);
    this.frame_node.matrixWorldNeedsUpdate = true;
  }

  /// Puts the pivot at the pose of `adjust` (its mirror lives in the points, not the pose).
  set_pose(adjust) {
    this.pivot.position.set(...adjust.translate);
    this.pivot.quaternion.setFromAxisAngle(new THREE.Vector3(0, 0, 1),
                                           THREE.MathUtils.degToRad(adjust.rotate_degrees));
    this.frame_node.updateMatrixWorld(true);
    this.viewer.request_render();
  }

  /// {translate, rotate_degrees} of the pivot's current pose, in the hole frame.
  adjust_of_pose() {
    const q = this.pivot.quaternion;
    // A turn about z only: q = (0, 0, sin θ/2, cos θ/2).
    let degrees = THREE.MathUtils.radToDeg(2 * Math.atan2(q.z, q.w));
    degrees = ((degrees + 540) % 360) - 180;
    const p = this.pivot.position;
    return {translate: [p.x, p.y, p.z], rotate_degrees: Math.round(degrees * 1000) / 1000};
  }

  /// Shows the /api/preview answer (world positions, placed with `adjust`).
  show(preview, adjust, point_size) {
    this.set_pose(adjust);
    const inverse = this.pivot.matrixWorld.clone().invert();
    const positions = new Float32Array(preview.positions.length);
    const p = new THREE.Vector3();
    for (let i = 0; i < positions.length; i += 3) {
      p.set(preview.positions[i], preview.positions[i + 1], preview.positions[i + 2]).applyMatrix4(inverse);
      positions[i] = p.x;
      positions[i + 1] = p.y;
      positions[i + 2] = p.z;
    }
    if (this.patch) {
      this.pivot.remove(this.patch);
      this.patch.geometry.dispose();
      this.patch.material.dispose();
    }
    const colored = preview.colors && preview.colors.length === preview.positions.length;
    this.patch = make_points(positions, colored ? preview.colors : null, point_size,
                             colored ? null : 0x64d2ff);
    this.patch.renderOrder = 5;
    this.pivot.add(this.patch);
    this.frame_node.visible = true;
    this.controls.attach(this.pivot);
    this.helper.visible = true;
    this.viewer.request_render();
  }

  /// Mirrors the shown points at once, before the server's answer: the pivot's coordinates are
  /// q = M · l (the pose applies the turn and move after the mirror), so toggling M flips q's y.
  mirror_locally() {
    if (!this.patch) return;
    this.patch.geometry.applyMatrix4(new THREE.Matrix4().makeScale(1, -1, 1));
    this.viewer.request_render();
  }

  hide() {
    this.controls.detach();
    this.helper.visible = false;
    this.frame_node.visible = false;
    this.viewer.request_render();
  }

  get visible() { return this.frame_node.visible; }
}
