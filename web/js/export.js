// The running scenario as a scenario file (docs/scenario.md), for servers from before
// get_scenario (which gives the room's own file, main.js asks for it first): the server's hello
// (robot, run length, end mode) with the gains, resolver and trajectory now in force. The hello
// describes the scenario's own disturbances only by target, kind and times, not their forces, so
// they cannot be written back, unless this page created the room from a scenario it holds; else
// the file says so in its description and lists them there.

/** @param known the scenario object this page created the current room from (an uploaded
 *  file, a recording's scenario), if any: its disturbances are written back as they were */
export function scenarioOf(state, known = null) {
  const h = state.hello;
  const sc = h.scenario || {};
  const waypoints = (sc.waypoints || []).map((w) => {
    const out = { t: w.t, X: [w.macro.x, w.macro.y, w.macro.phi_deg] };
    if (w.micro) out.x = [w.micro.x, w.micro.y, w.micro.psi_deg];
    return out;
  });
  const own = known && Array.isArray(known.disturbances) ? [] : sc.disturbances || [];
  const desc = own.length
    ? `exported by the mmsim viewer at t = ${state.latest ? state.latest.t.toFixed(3) : '?'} s; the scenario's own disturbances are not in the server's hello and are left out: ${own.map((d) => `${d.kind} on ${d.target} from ${d.start} s${d.duration > 0 ? ` for ${d.duration} s` : ''}`).join('; ')}`
    : `exported by the mmsim viewer at t = ${state.latest ? state.latest.t.toFixed(3) : '?'} s`;
  const out = {
    name: sc.name || 'exported',
    description: desc,
    params: h.params,
    trajectory: { waypoints },
    disturbances: known && Array.isArray(known.disturbances) ? known.disturbances : [],
    gains: state.gains || h.gains,
    resolver: state.resolver || h.resolver,
    duration: sc.duration,
    end: sc.end_mode,
  };
  if (h.limits && Array.isArray(h.limits.tau_min)) out.tau_min = { macro: h.limits.tau_min[0], micro: h.limits.tau_min[1] };
  if (h.limits && typeof h.limits.force_limit === 'number') out.force_limit = h.limits.force_limit;
  return out;
}
