// murmur monitor dashboard: polls /api/state (and /api/components and /api/ellipsoids
// incrementally, /api/occupancy every 2 s) once a second; the 3D view is map3d.js.
'use strict';
// Stacked kinds: a MapDelta as its two parts, components and supports (docs/monitor.md); its
// total (map_delta) only for a state without the parts.
const KINDS = ['components', 'supports', 'view_delta', 'telemetry', 'point_delta'];
const KINDS_UNSPLIT = ['map_delta', 'view_delta', 'telemetry', 'point_delta'];
const haveChart = typeof Chart !== 'undefined';
const charts = {};
const ellipses = [];
// The evaluation grid from above (/api/occupancy), as an image of its pixels: walls dark,
// free light, unknown grey; refetched every 2 s.
let occupancy = null, occupancyImage = null, occupancyFetched = 0;
const OCCUPANCY_COLOURS = { '0': [190, 190, 190, 255], '1': [250, 250, 250, 255], '2': [35, 35, 35, 255] };
let nextEllipse = 0, nextEllipsoid = 0;
let drawCount = 0;

function robotColor(robot, alpha) { return 'hsla(' + ((robot * 137) % 360) + ', 70%, 45%, ' + alpha + ')'; }
function kindShade(k) { return [1.0, 0.75, 0.5, 0.3, 0.15][k]; }

function makeCharts() {
  if (!haveChart) { document.getElementById('nochart').style.display = 'block'; return; }
  const common = { animation: false, responsive: true, maintainAspectRatio: false, parsing: false, normalized: true,
                   elements: { point: { radius: 0 } }, plugins: { legend: { labels: { boxWidth: 10, font: { size: 10 } } } } };
  charts.traffic = new Chart(document.getElementById('traffic'), { type: 'line', data: { datasets: [] },
    options: Object.assign({}, common, { scales: { x: { type: 'linear', title: { display: true, text: 'simulated s' } },
                                                    y: { stacked: true, beginAtZero: true, title: { display: true, text: 'kB/s' } } } }) });
  charts.cumulative = new Chart(document.getElementById('cumulative'), { type: 'line', data: { datasets: [] },
    options: Object.assign({}, common, { scales: { x: { type: 'linear', title: { display: true, text: 'simulated s' } },
                                                    y: { type: 'logarithmic', title: { display: true, text: 'bytes' } } } }) });
  charts.entropy = new Chart(document.getElementById('entropy'), { type: 'line', data: { datasets: [] },
    options: Object.assign({}, common, { scales: { x: { type: 'linear', title: { display: true, text: 'simulated s' } },
                                                    y: { beginAtZero: true, title: { display: true, text: 'bits' } } } }) });
  charts.coverage = new Chart(document.getElementById('coverage'), { type: 'line', data: { datasets: [] },
    options: Object.assign({}, common, { scales: { x: { type: 'linear', title: { display: true, text: 'simulated s' } },
                                                    y: { min: 0, max: 100, title: { display: true, text: '% of the reachable volume' } } } }) });
}

// "42.10 % of 1234.5 m3 reachable", "computing the reachable volume" or "" (no evaluation).
function coverageText(s) {
  const c = s.coverage;
  if (!c) return '';
  if (c.reachable_fraction === null) return c.computing ? 'computing the reachable volume' : 'reachable volume unknown';
  return (100 * c.reachable_fraction).toFixed(2) + ' % of ' + c.reachable_m3.toFixed(1) + ' m3 reachable';
}

function series(xs, ys, scale) {
  const out = [];
  for (let i = 0; i < xs.length && i < ys.length; ++i) if (ys[i] !== null) out.push({ x: xs[i], y: ys[i] * scale });
  return out;
}

function drawCharts(s) {
  if (!haveChart) return 0;
  const h = s.history;
  const traffic = [];
  for (const robot of Object.keys(h.payload_bytes_per_s)) {
    const streams = h.payload_bytes_per_s[robot];
    const kinds = (streams.components || streams.supports || !streams.map_delta) ? KINDS : KINDS_UNSPLIT;
    kinds.forEach((kind, k) => {
      const ys = streams[kind];
      if (!ys) return;
      traffic.push({ label: 'r' + robot + ' ' + kind, data: series(h.sim_s, ys, 0.001), fill: true,
                     borderColor: robotColor(+robot, 1), backgroundColor: robotColor(+robot, kindShade(k)), borderWidth: 1 });
    });
  }
  charts.traffic.data.datasets = traffic;
  const c = h.cumulative;
  const cum = [['team payload', c.payload_bytes, '#1f77b4'], ['team wire (RTPS)', c.wire_bytes, '#ff7f0e'],
               ['counterfactual: novel points', c.novel_points_bytes, '#2ca02c'], ['counterfactual: raw depth', c.raw_depth_bytes, '#d62728']];
  charts.cumulative.data.datasets = cum.filter(d => d[1] && d[1].some(v => v !== null && v > 0)).map(d => (
    { label: d[0], data: series(h.sim_s, d[1], 1).filter(p => p.y > 0), borderColor: d[2], backgroundColor: d[2], borderWidth: 2 }));
  const ent = s.entropy ? s.entropy.series.map(p => ({ x: p[0], y: p[1] })) : [];
  charts.entropy.data.datasets = [{ label: 'entropy reduction', data: ent, borderColor: '#9467bd', backgroundColor: '#9467bd', borderWidth: 2 }];
  const cov = s.coverage ? s.coverage.series.map(p => ({ x: p[0], y: 100 * p[1] })) : [];
  charts.coverage.data.datasets = [{ label: 'observed / reachable', data: cov, borderColor: '#17becf', backgroundColor: '#17becf', borderWidth: 2 }];
  charts.traffic.update(); charts.cumulative.update(); charts.entropy.update(); charts.coverage.update();
  document.getElementById('drawn').setAttribute('data-traffic-streams', traffic.map(d => d.label).join(','));
  return traffic.reduce((n, d) => n + d.data.length, 0);
}

function drawMap(s) {
  const canvas = document.getElementById('map');
  // Draw at the displayed size: metres stay square whatever the window's width.
  if (canvas.clientWidth > 0 && canvas.width !== canvas.clientWidth) canvas.width = canvas.clientWidth;
  if (canvas.clientHeight > 0 && canvas.height !== canvas.clientHeight) canvas.height = canvas.clientHeight;
  const ctx = canvas.getContext('2d');
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  const lo = s.world_box.min_W, hi = s.world_box.max_W;
  const pad = 10;
  const scale = Math.min((canvas.width - 2 * pad) / (hi[0] - lo[0]), (canvas.height - 2 * pad) / (hi[1] - lo[1]));
  // The box centred in the canvas, metres square.
  const padX = (canvas.width - (hi[0] - lo[0]) * scale) / 2, padY = (canvas.height - (hi[1] - lo[1]) * scale) / 2;
  const X = x => padX + (x - lo[0]) * scale;
  const Y = y => canvas.height - padY - (y - lo[1]) * scale;  // +y (north) up
  const boxW = (hi[0] - lo[0]) * scale, boxH = (hi[1] - lo[1]) * scale;
  ctx.strokeStyle = '#000'; ctx.lineWidth = 2;
  ctx.strokeRect(X(lo[0]), Y(hi[1]), boxW, boxH);
  // What the evaluation grid knows, and on request the team's GMM components, clipped to the
  // world box (a large component's 2-sigma ellipse reaches past the walls).
  ctx.save();
  ctx.beginPath(); ctx.rect(X(lo[0]), Y(hi[1]), boxW, boxH); ctx.clip();
  if (occupancyImage) {
    ctx.imageSmoothingEnabled = false;
    const w = occupancy.width * occupancy.pixel_m, h = occupancy.height * occupancy.pixel_m;
    ctx.drawImage(occupancyImage, X(occupancy.min_W[0]), Y(occupancy.min_W[1] + h), w * scale, h * scale);
  }
  const gmm = document.getElementById('show-gmm');
  if (!occupancyImage || (gmm && gmm.checked)) {
    for (const e of ellipses) {
      ctx.beginPath();
      ctx.ellipse(X(e[1]), Y(e[2]), Math.max(0.5, e[3] * scale), Math.max(0.5, e[4] * scale), -e[5], 0, 2 * Math.PI);
      ctx.fillStyle = robotColor(e[0], 0.25); ctx.fill();
    }
  }
  ctx.restore();
  document.getElementById('drawn').setAttribute('data-map-box',
    [X(lo[0]), Y(hi[1]), boxW, boxH, canvas.width, canvas.height].map(v => v.toFixed(1)).join(','));
  for (const v of s.views) {
    ctx.save(); ctx.translate(X(v[1]), Y(v[2])); ctx.rotate(-v[3]);
    ctx.beginPath(); ctx.moveTo(6, 0); ctx.lineTo(-3, 3); ctx.lineTo(-3, -3); ctx.closePath();
    ctx.strokeStyle = robotColor(v[0], 0.9); ctx.lineWidth = 1; ctx.stroke(); ctx.restore();
  }
  let markers = 0;
  for (const r of s.robots) {
    ctx.strokeStyle = robotColor(r.robot, 0.8); ctx.lineWidth = 1.5; ctx.beginPath();
    r.trail.forEach((p, i) => { if (i === 0) ctx.moveTo(X(p[0]), Y(p[1])); else ctx.lineTo(X(p[0]), Y(p[1])); });
    ctx.stroke();
    if (!r.p_W) continue;
    ctx.beginPath(); ctx.arc(X(r.p_W[0]), Y(r.p_W[1]), 6, 0, 2 * Math.PI);
    ctx.fillStyle = robotColor(r.robot, 1); ctx.fill();
    ctx.fillStyle = '#000'; ctx.font = '12px sans-serif'; ctx.fillText('r' + r.robot, X(r.p_W[0]) + 8, Y(r.p_W[1]) - 8);
    ++markers;
  }
  return markers;
}

function drawTable(s) {
  const kB = v => (v === null || v === undefined) ? 'n/a' : (v / 1000).toFixed(2);
  // Per kind: payload, or payload / wire when RTPS_SENT statistics are measured (wire apportioned, docs/monitor.md).
  const cell = (p, w) => w ? kB(p) + ' / ' + kB(w) : kB(p);
  let html = '<tr><th>robot</th><th>state</th><th>comp kB/s</th><th>supp kB/s</th><th>view kB/s</th><th>tel kB/s</th><th>pts kB/s</th>' +
             '<th>stats kB/s</th><th>proto kB/s</th><th>wire kB/s</th><th>components</th><th>views</th></tr>';
  for (const r of s.robots) {
    const p = r.payload_bytes_per_s, w = r.wire_bytes_per_s_by_kind;
    html += '<tr class="robot-row"><td>' + r.robot + '</td><td>' + r.state + '</td><td>' + cell(p.components, w && w.components) +
            '</td><td>' + cell(p.supports, w && w.supports) + '</td><td>' + cell(p.view_delta, w && w.view_delta) + '</td><td>' + cell(p.telemetry, w && w.telemetry) +
            '</td><td>' + cell(p.point_delta, w && w.point_delta) + '</td><td>' + kB(w ? w.statistics : null) +
            '</td><td>' + kB(w ? w.protocol : null) + '</td><td>' + kB(r.wire_bytes_per_s) +
            '</td><td>' + r.components + '</td><td>' + r.views + '</td></tr>';
  }
  html += '<tr><td colspan="12" style="text-align:left">' + (s.wire_measured
    ? 'payload / wire kB/s per simulated second; wire per kind apportioned from RTPS_SENT (estimate), proto = discovery, heartbeats, acknacks, resends'
    : 'payload kB/s per simulated second; wire n/a: the robots publish no RTPS_SENT statistics') + '</td></tr>';
  document.getElementById('robots').innerHTML = html;
}

async function fetchOccupancy() {
  if (occupancy && Date.now() - occupancyFetched < 2000) return;
  occupancyFetched = Date.now();
  const o = await (await fetch('/api/occupancy', { cache: 'no-store' })).json();
  if (!o.cells || o.cells.length !== o.width * o.height) return;
  const c = document.createElement('canvas');
  c.width = o.width; c.height = o.height;
  const cx = c.getContext('2d');
  const img = cx.createImageData(o.width, o.height);
  for (let y = 0; y < o.height; ++y)
    for (let x = 0; x < o.width; ++x)  // rows from y minimum; the image's first row is north
      img.data.set(OCCUPANCY_COLOURS[o.cells[y * o.width + x]] || OCCUPANCY_COLOURS['0'], 4 * ((o.height - 1 - y) * o.width + x));
  cx.putImageData(img, 0, 0);
  occupancy = o; occupancyImage = c;
  const count = ch => o.cells.split(ch).length - 1;
  const marker = document.getElementById('drawn');
  marker.setAttribute('data-occupancy', o.width + 'x' + o.height);
  marker.setAttribute('data-occupancy-free', String(count('1')));
  marker.setAttribute('data-occupancy-obstacles', String(count('2')));
}

// Fetches the rows of an append-only list from `since` on (at most 20 pages per tick), hands
// each page to `take`, returns the next index to ask for.
async function fetchPaged(url, key, since, take) {
  for (let i = 0; i < 20; ++i) {
    const page = await (await fetch(url + '?since=' + since, { cache: 'no-store' })).json();
    take(page[key]);
    since = page.next;
    if (since >= page.total || page[key].length === 0) break;
  }
  return since;
}

// A canvas's place on the page in CSS pixels: left, top, width, height.
function pageRect(id) {
  const r = document.getElementById(id).getBoundingClientRect();
  return [r.left + window.scrollX, r.top + window.scrollY, r.width, r.height].map(v => v.toFixed(1)).join(',');
}

async function tick() {
  try {
    const res = await fetch('/api/state', { cache: 'no-store' });
    const s = await res.json();
    if (s.world_box) {
      nextEllipse = await fetchPaged('/api/components', 'ellipses', nextEllipse, rows => { for (const e of rows) ellipses.push(e); });
      if (Map3d.status() === 'yes') nextEllipsoid = await fetchPaged('/api/ellipsoids', 'ellipsoids', nextEllipsoid, Map3d.addEllipsoids);
      await fetchOccupancy();
      document.getElementById('scenario').textContent = '- ' + s.scenario + ' (' + s.config_name + ')';
      const covered = coverageText(s);
      const explored = (s.entropy ? (100 * s.entropy.fraction_of_box).toFixed(2) + ' % of the box explored' : 'no evaluation') +
                       (covered ? ', covered ' + covered : '');
      document.getElementById('coverage-text').textContent = covered ? '- ' + covered : '';
      document.getElementById('status').textContent = 'sim ' + s.sim_s.toFixed(1) + ' / ' + s.duration_s.toFixed(1) + ' s, ' + explored +
        ', ' + s.robots.length + ' robots, ' + ellipses.length + ' components drawn, ' + s.views.length + ' views' + (s.final ? ' (run finished)' : '');
      const points = drawCharts(s);
      const markers = drawMap(s);
      const markers3d = Map3d.update(s);
      showMap3dCount();
      drawTable(s);
      ++drawCount;
      const marker = document.getElementById('drawn');
      marker.setAttribute('data-draws', String(drawCount));
      marker.setAttribute('data-robot-markers', String(markers));
      marker.setAttribute('data-traffic-points', String(points));
      marker.setAttribute('data-entropy-points', String(s.entropy ? s.entropy.series.length : 0));
      marker.setAttribute('data-coverage-points', String(s.coverage ? s.coverage.series.length : 0));
      marker.setAttribute('data-coverage', covered);
      marker.setAttribute('data-ellipses', String(ellipses.length));
      marker.setAttribute('data-charts', haveChart ? 'yes' : 'no');
      marker.setAttribute('data-sim-s', String(s.sim_s));
      marker.setAttribute('data-3d', Map3d.status());
      marker.setAttribute('data-ellipsoids', String(Map3d.drawn()));
      marker.setAttribute('data-ellipsoids-hidden', String(Map3d.hidden()));
      marker.setAttribute('data-3d-robot-markers', String(markers3d));
      marker.setAttribute('data-map-rect', pageRect('map'));
      marker.setAttribute('data-map3d-rect', pageRect('map3d'));
      marker.textContent = 'drawn';
    }
  } catch (err) {
    document.getElementById('status').textContent = 'monitor unreachable: ' + err;
  }
  setTimeout(tick, 1000);
}

// The 3D view's options: from the page's URL (?sigma=1|2&colour=height|owner&max=M|all), then
// from its controls.
function map3dOptions() {
  const q = new URLSearchParams(window.location.search);
  const sigma = document.getElementById('e3-sigma'), colour = document.getElementById('e3-colour'), max = document.getElementById('e3-max');
  if (q.has('sigma')) sigma.value = q.get('sigma');
  if (q.has('colour')) colour.value = q.get('colour');
  if (q.has('max')) max.value = q.get('max');
  const read = () => ({ sigma: +sigma.value || 1, colour: colour.value || 'height',
                        maxAxisM: max.value === 'all' ? Infinity : (+max.value || Infinity) });
  for (const control of [sigma, colour, max]) control.addEventListener('change', () => { Map3d.setOptions(read()); showMap3dCount(); });
  return read();
}

function showMap3dCount() {
  document.getElementById('e3-count').textContent = Map3d.drawn() + ' drawn' +
    (Map3d.hidden() > 0 ? ', ' + Map3d.hidden() + ' larger ones left out' : '');
}

makeCharts();
if (!Map3d.init(document.getElementById('map3d'), map3dOptions())) document.getElementById('nothree').style.display = 'block';
tick();
