// Page logic: forms and plots only; all science runs in worker.js.
const $ = (id) => document.getElementById(id);
const worker = new Worker(new URL("./worker.js", import.meta.url), { type: "module" });

function setStatus(text, isError = false) {
  $("status").textContent = text;
  $("status").className = isError ? "error" : "muted";
}

function parseCsv(text) {
  const [header, ...rows] = text.trim().split("\n");
  const keys = header.split(",");
  return rows.map((r) => Object.fromEntries(r.split(",").map((v, i) => [keys[i], v])));
}

function drawMap(track, plan) {
  const c = $("map"), g = c.getContext("2d");
  g.clearRect(0, 0, c.width, c.height);
  const pts = track.map((s) => [Number(s.lon_deg), Number(s.lat_deg)]);
  const wps = plan.plans.flatMap((p) => p.waypoints.map((w) => [w.lon_deg, w.lat_deg]));
  const all = pts.concat(wps);
  const lons = all.map((p) => p[0]), lats = all.map((p) => p[1]);
  const pad = 0.05;
  const x0 = Math.min(...lons) - pad, x1 = Math.max(...lons) + pad, y0 = Math.min(...lats) - pad, y1 = Math.max(...lats) + pad;
  const k = Math.min((c.width - 40) / (x1 - x0), (c.height - 40) / (y1 - y0));
  const X = (lon) => 20 + (lon - x0) * k, Y = (lat) => c.height - 20 - (lat - y0) * k;
  g.setLineDash([6, 4]); g.strokeStyle = "#8794a6"; g.beginPath();
  wps.forEach(([lon, lat], i) => (i ? g.lineTo(X(lon), Y(lat)) : g.moveTo(X(lon), Y(lat))));
  g.stroke(); g.setLineDash([]);
  g.strokeStyle = "#0b6bcb"; g.lineWidth = 2; g.beginPath();
  pts.forEach(([lon, lat], i) => (i ? g.lineTo(X(lon), Y(lat)) : g.moveTo(X(lon), Y(lat))));
  g.stroke();
  const dot = ([lon, lat], color) => { g.fillStyle = color; g.beginPath(); g.arc(X(lon), Y(lat), 5, 0, 2 * Math.PI); g.fill(); };
  dot(pts[0], "#1a8f3c"); dot(pts[pts.length - 1], "#c2410c");
  g.fillStyle = "#0c1c30"; g.font = "12px system-ui";
  g.fillText(`${x0.toFixed(2)}°`, 20, c.height - 4); g.fillText(`${x1.toFixed(2)}°`, c.width - 60, c.height - 4);
  g.fillText(`${y1.toFixed(2)}°N`, 4, 14);
  g.fillStyle = "#1a8f3c"; g.fillText("● deployment", 20, 30); g.fillStyle = "#c2410c"; g.fillText("● end of run", 110, 30);
}

function drawProfile(track) {
  const c = $("profile"), g = c.getContext("2d");
  g.clearRect(0, 0, c.width, c.height);
  const t = track.map((s) => Number(s.t_s) / 3600), z = track.map((s) => Number(s.depth_m));
  const seabed = track.map((s) => (s.altitude_m === "" ? NaN : Number(s.altitude_m) + Number(s.depth_m)));
  const tMax = Math.max(...t, 1), zMax = Math.max(...z, ...seabed.filter(Number.isFinite), 10) * 1.05;
  const X = (h) => 40 + (h / tMax) * (c.width - 50), Y = (d) => 10 + (d / zMax) * (c.height - 40);
  g.fillStyle = "#c9b48a"; g.beginPath(); g.moveTo(X(0), Y(zMax));
  seabed.forEach((d, i) => Number.isFinite(d) && g.lineTo(X(t[i]), Y(d)));
  g.lineTo(X(t[t.length - 1]), Y(zMax)); g.closePath(); g.fill();
  g.strokeStyle = "#0b6bcb"; g.lineWidth = 1; g.beginPath();
  z.forEach((d, i) => (i ? g.lineTo(X(t[i]), Y(d)) : g.moveTo(X(t[i]), Y(d))));
  g.stroke();
  g.fillStyle = "#0c1c30"; g.font = "12px system-ui";
  g.fillText("0 m", 4, 16); g.fillText(`${zMax.toFixed(0)} m`, 2, c.height - 30);
  g.fillText(`${tMax.toFixed(1)} h`, c.width - 50, c.height - 8); g.fillText("time →", c.width / 2, c.height - 8);
}

function showMetrics(m) {
  const rows = [
    ["executed distance", `${m.executed_distance_km.toFixed(3)} km`],
    ["duration", `${m.duration_h.toFixed(2)} h`],
    ["completed / recovered", `${m.completed} / ${m.recovered}`],
    ["recovery time", m.recovery_time_h == null ? "—" : `${m.recovery_time_h.toFixed(2)} h`],
    ["hard violations", m.hard_violations],
    ["dives", m.dives],
    ["accepted observations", `${m.accepted_observations} of ${m.total_observations}`],
    ["max sampled depth", m.max_sampled_depth_m == null ? "—" : `${m.max_sampled_depth_m.toFixed(1)} m`],
    ["mean observation depth", m.mean_observation_depth_m == null ? "—" : `${m.mean_observation_depth_m.toFixed(1)} m`],
    ["reconstruction skill S_rec", m.skill == null ? "—" : m.skill.toFixed(6)],
    ["RMSE prior → posterior", `${m.rmse_prior.toFixed(4)} → ${m.rmse_post.toFixed(4)}`],
    ["states", m.states],
  ];
  $("metrics").querySelector("tbody").innerHTML = rows.map(([k, v]) => `<tr><td>${k}</td><td>${v}</td></tr>`).join("");
}

function showDownloads(files) {
  const links = Object.entries(files).map(([name, text]) => {
    const url = URL.createObjectURL(new Blob([text], { type: name.endsWith(".json") ? "application/json" : "text/csv" }));
    return `<a href="${url}" download="${name}">${name}</a>`;
  });
  $("downloads").innerHTML = `Artifacts: ${links.join("")}`;
}

async function showBundle(bytes, name) {
  const url = URL.createObjectURL(new Blob([bytes], { type: "application/zip" }));
  const hash = new Uint8Array(await crypto.subtle.digest("SHA-256", bytes));
  const hex = [...hash].map((b) => b.toString(16).padStart(2, "0")).join("");
  $("bundle").innerHTML = `Bundle: <a id="bundle-link" href="${url}" download="${name}">${name}</a>
    (${bytes.length} bytes, <code id="bundle-digest">sha256:${hex}</code>)`;
}

const PLANNER_NOTES = {
  "direct": "deployment and recovery only",
  "transect": "three seeded cross-track waypoints",
  "bathy-astar": "A* avoiding shallow water",
  "current-astar": "A* avoiding adverse and cross currents",
  "science-astar": "A* toward sampling value, 5 waypoints, midpoint dwell",
  "fastest-astar": "A* on travel time over mean currents",
};

function fill(select, values, label, keep) {
  if (select.options.length === values.length) return;
  select.innerHTML = values.map((v) => `<option value="${v}">${label(v)}</option>`).join("");
  if (keep && values.includes(keep)) select.value = keep;
}

worker.onmessage = (event) => {
  const msg = event.data;
  if (msg.type === "ready") {
    fill($("episode-select"), msg.episodes, (v) => v.toUpperCase(), msg.id);
    $("episode-select").value = msg.id;
    fill($("planner"), msg.planners, (v) => `${v} — ${PLANNER_NOTES[v] || ""}`, "direct");
    $("episode-title").textContent = `${msg.title} (${msg.id})`;
    const p = msg.preflight[0];
    $("preflight").textContent = `Preflight: deployment–recovery ${p.separation_km.toFixed(3)} km; no-current lower bound ${p.lower_bound_h.toFixed(3)} h; slack ${p.slack_h.toFixed(2)} h in the 60 h horizon.`;
    $("run").disabled = false;
    setStatus("Ready.");
  } else if (msg.type === "result") {
    $("results").hidden = false;
    showMetrics(msg.metrics);
    $("fingerprint").textContent = msg.fingerprint;
    const track = parseCsv(msg.files["track.csv"]);
    drawMap(track, JSON.parse(msg.files["plan.json"]));
    drawProfile(track);
    showDownloads(msg.files);
    showBundle(msg.bundle, msg.bundleName);
    $("run").disabled = false;
    setStatus(`Mission simulated, observed and scored in ${msg.elapsedMs.toFixed(1)} ms.`);
  } else if (msg.type === "bundle-verified") {
    const b = msg.summary;
    $("bundle-check").className = "";
    $("bundle-check").textContent = `${msg.name}: verified — episode ${b.episode}, checksums, episode digest and fingerprint ${b.fingerprint} hold.`;
  } else if (msg.type === "bundle-error") {
    $("bundle-check").className = "error";
    $("bundle-check").textContent = msg.message;
  } else if (msg.type === "error") {
    $("run").disabled = false;
    setStatus(`Error: ${msg.message}`, true);
  }
};

$("bundle-input").addEventListener("change", (e) => {
  if (!e.target.files.length) return;
  $("bundle-check").className = "muted";
  $("bundle-check").textContent = `Checking ${e.target.files[0].name}…`;
  worker.postMessage({ type: "verify-bundle", file: e.target.files[0] });
});

$("episode-select").addEventListener("change", () => {
  $("run").disabled = true;
  setStatus("Loading the episode…");
  worker.postMessage({ type: "episode", id: $("episode-select").value });
});

$("run-form").addEventListener("submit", (e) => {
  e.preventDefault();
  const seed = Number($("seed").value);
  if (!Number.isInteger(seed) || seed < 0 || seed > 4294967295) {
    setStatus("Seed must be a whole number from 0 to 4294967295.", true);
    return;
  }
  $("run").disabled = true;
  setStatus("Running…");
  worker.postMessage({ type: "run", planner: $("planner").value, seed, dive: $("dive").value });
});
