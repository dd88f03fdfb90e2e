// One drawn skeleton: a sphere per joint and a cylinder per bone, placed from a flat array of
// joint positions (x, y, z per joint, in the file's length unit). The joint meshes' positions
// are the numbers drawn, and what the test state reports (JS doubles, not float32 buffers).
import * as THREE from 'three';

const UP = new THREE.Vector3(0, 1, 0);

export class Actor {
  // skeleton: {joints: [names], parents: [index of the parent joint, -1 for the root]}
  // size: a length of the skeleton's scale (its height), for the radii.
  constructor(skeleton, color, size) {
    this.skeleton = skeleton;
    this.group = new THREE.Group();
    const n = skeleton.joints.length;
    const jointGeo = new THREE.SphereGeometry(size * 0.018, 12, 8);
    const boneGeo = new THREE.CylinderGeometry(size * 0.009, size * 0.009, 1, 8, 1);
    const jointMat = new THREE.MeshLambertMaterial({ color });
    const boneMat = new THREE.MeshLambertMaterial({ color: new THREE.Color(color).multiplyScalar(0.75) });
    this.jointMat = jointMat;
    this.boneMat = boneMat;
    this.joints = [];
    this.bones = [];
    for (let j = 0; j < n; ++j) {
      const m = new THREE.Mesh(jointGeo, jointMat);
      m.userData = { joint: j, name: skeleton.joints[j], actor: this };
      this.group.add(m);
      this.joints.push(m);
      const p = skeleton.parents[j];
      if (p >= 0) {
        const b = new THREE.Mesh(boneGeo, boneMat);
        this.group.add(b);
        this.bones.push({ mesh: b, from: p, to: j });
      }
    }
  }

  setColor(color) {
    this.jointMat.color.setHex(color);
    this.boneMat.color.setHex(color).multiplyScalar(0.75);
  }

  // positions: array-like of 3·joints numbers.
  set(positions, offset = 0) {
    for (let j = 0; j < this.joints.length; ++j) {
      const k = offset + 3 * j;
      this.joints[j].position.set(positions[k], positions[k + 1], positions[k + 2]);
    }
    const d = new THREE.Vector3();
    for (const b of this.bones) {
      const a = this.joints[b.from].position, c = this.joints[b.to].position;
      d.subVectors(c, a);
      const len = d.length();
      b.mesh.visible = len > 0;
      if (len === 0) continue;
      b.mesh.position.addVectors(a, c).multiplyScalar(0.5);
      b.mesh.quaternion.setFromUnitVectors(UP, d.divideScalar(len));
      b.mesh.scale.set(1, len, 1);
    }
  }

  // The drawn joint positions, [[x, y, z], ...] in the data's frame (the group's own
  // placement, e.g. side by side, is a display offset and not part of them).
  drawn() {
    return this.joints.map((m) => [m.position.x, m.position.y, m.position.z]);
  }

  // World position of the joint highest up (for a label above the skeleton).
  top() {
    let best = null;
    for (const m of this.joints) {
      const w = m.getWorldPosition(new THREE.Vector3());
      if (!best || w.y > best.y) best = w;
    }
    return best;
  }
}

// Bounding box of flat position arrays (3 numbers per point).
export function boundsOf(arrays) {
  const box = new THREE.Box3();
  const v = new THREE.Vector3();
  for (const a of arrays)
    for (let i = 0; i + 2 < a.length; i += 3) box.expandByPoint(v.set(a[i], a[i + 1], a[i + 2]));
  return box;
}

// A palette that reads on a light background; colours are saturated (the screenshot test
// tells drawn skeletons from the grey grid and background by saturation).
export const PALETTE = [0xe4572e, 0x2e86de, 0x17a34a, 0x9b3fd1, 0xe0a800, 0xd6336c, 0x0ea5a5, 0x8c5a2b];
