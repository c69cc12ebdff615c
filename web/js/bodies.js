// Every frame as the generic one (protocol/README.md, "State frames of a spatial room"): `bodies[]`
// with poses, desired poses and errors, `cables` with their tensions, `disturbance.F_ext` per
// body. The views, plots and trail read only that form. A frame that carries `bodies` is used as
// it is; an older planar frame (`macro`, `micro`, `desired`, `error`, `F_D`, `F_d`: a recording
// from before every frame carried bodies) is read into it once, through the room's robot.

const D2R = Math.PI / 180;
const seen = new WeakMap();

/** Unit quaternion [w, x, y, z] of a turn by `deg` about world z. */
export function quatZ(deg) {
  const h = 0.5 * (deg || 0) * D2R;
  return [Math.cos(h), 0, 0, Math.sin(h)];
}

/** Angle about z (deg) of a quaternion [w, x, y, z] (a dim-2 robot's bodies turn about z only). */
export function yawOf(q) {
  return Array.isArray(q) ? 2 * Math.atan2(q[3], q[0]) / D2R : 0;
}

/** b − a in (−180, 180] deg. */
export function angleDiff(b, a) {
  let d = b - a;
  d -= 360 * Math.round(d / 360);
  return d;
}

// a planar pose {x, y, phi_deg | psi_deg} of stage j
const angleOf = (pose) => (pose ? (typeof pose.phi_deg === 'number' ? pose.phi_deg : pose.psi_deg) || 0 : 0);

/** The generic form of frame f (f itself when it carries `bodies`); null for no frame. */
export function genericFrame(hello, f) {
  if (!f || Array.isArray(f.bodies)) return f || null;
  if (!f.macro || !hello || !hello.robot || !Array.isArray(hello.robot.bodies)) return f;
  const hit = seen.get(f);
  if (hit) return hit;
  const stages = ['macro', 'micro'];
  const bodies = hello.robot.bodies.slice(0, 2).map((b, j) => {
    // micro defaults to the macro pose (the paper's choice for a missing micro)
    const pose = f[stages[j]] || f.macro;
    const des = f.desired ? f.desired[stages[j]] || f.desired.macro : null;
    const err = f.error ? f.error[stages[j]] : null;
    const out = { name: b.name, p: [pose.x, pose.y, 0], q: quatZ(angleOf(pose)) };
    if (des) { out.p_des = [des.x, des.y, 0]; out.q_des = quatZ(angleOf(des)); }
    if (err) { out.err_mm = 1000 * Math.hypot(err.x, err.y); out.rot_err_deg = Math.abs(angleOf(err)); }
    return out;
  });
  const g = Object.assign({}, f, { bodies });
  const d = f.disturbance;
  if (d && (d.F_D || d.F_d)) {
    const w = (F) => (Array.isArray(F) ? [F[0], F[1], 0, 0, 0, F[2]] : [0, 0, 0, 0, 0, 0]);
    g.disturbance = Object.assign({}, d, { F_ext: [w(d.F_D), w(d.F_d)] });
  }
  seen.set(f, g);
  return g;
}
