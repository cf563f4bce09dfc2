// The live view: the state arrives as server-sent events from /events (about 4 a second)
// and is drawn whole each time. No libraries: a base station may have no internet.
'use strict';

const COLORS = ['#1565c0', '#d84315', '#2e7d32', '#6a1b9a', '#00838f', '#ad1457'];
const SVG = 'http://www.w3.org/2000/svg';
const robotColors = new Map();

function colorOf(robot) {
  if (!robotColors.has(robot)) robotColors.set(robot, COLORS[robotColors.size % COLORS.length]);
  return robotColors.get(robot);
}

function el(name, attrs, parent) {
  const node = document.createElementNS(SVG, name);
  for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, v);
  if (parent) parent.appendChild(node);
  return node;
}

// The extent of everything drawn, so the whole map fits the screen.
function bounds(state) {
  const b = { minX: Infinity, minY: Infinity, maxX: -Infinity, maxY: -Infinity };
  const add = (x, y) => {
    b.minX = Math.min(b.minX, x); b.maxX = Math.max(b.maxX, x);
    b.minY = Math.min(b.minY, y); b.maxY = Math.max(b.maxY, y);
  };
  for (const robot of Object.values(state.robots)) {
    for (const l of (robot.map ? robot.map.lines : [])) { add(l[0], l[1]); add(l[2], l[3]); }
    for (const p of robot.trajectory) add(p[0], p[1]);
    if (robot.pose) add(robot.pose.x, robot.pose.y);
  }
  if (!isFinite(b.minX)) return { minX: -5, minY: -5, maxX: 5, maxY: 5 };
  const margin = 1;
  return { minX: b.minX - margin, minY: b.minY - margin, maxX: b.maxX + margin, maxY: b.maxY + margin };
}

function drawMap(state) {
  const svg = document.getElementById('map');
  const b = bounds(state);
  // y up, as in the map frame: the group flips it, the viewBox is in flipped coordinates.
  svg.setAttribute('viewBox', `${b.minX} ${-b.maxY} ${b.maxX - b.minX} ${b.maxY - b.minY}`);
  svg.replaceChildren();
  const world = el('g', { transform: 'scale(1,-1)' }, svg);
  const stroke = (w) => ({ 'stroke-width': w, 'vector-effect': 'non-scaling-stroke' });
  for (const [id, robot] of Object.entries(state.robots)) {
    const color = colorOf(id);
    const g = el('g', { class: 'robot-layer', 'data-robot': id }, world);
    for (const l of (robot.map ? robot.map.lines : [])) {
      // Each robot's map in its own colour: two wheelchairs' maps are two maps.
      el('line', { class: 'landmark', x1: l[0], y1: l[1], x2: l[2], y2: l[3], stroke: color,
                   'stroke-linecap': 'round', ...stroke(3.5) }, g);
    }
    if (robot.trajectory.length > 1) {
      el('polyline', { class: 'trajectory', fill: 'none', stroke: color, 'stroke-opacity': 0.45,
                       'stroke-dasharray': '4 3', points: robot.trajectory.map((p) => p.join(',')).join(' '),
                       ...stroke(1.5) }, g);
    }
    if (robot.pose) {
      const p = robot.pose;
      for (const q of robot.scan.points) {
        el('circle', { class: 'scan-point', cx: q[0], cy: q[1], r: 0.04, fill: '#555', 'fill-opacity': 0.6 }, g);
      }
      for (const l of robot.scan.lines) {
        el('line', { class: 'scan-line', x1: l[0], y1: l[1], x2: l[2], y2: l[3], stroke: '#f9a825',
                     'stroke-opacity': 0.9, ...stroke(2.5) }, g);
      }
      const deg = (a) => (a * 180) / Math.PI;
      el('ellipse', { class: 'pose-ellipse', cx: p.x, cy: p.y, rx: Math.max(p.ellipse.major, 0.01),
                      ry: Math.max(p.ellipse.minor, 0.01), fill: color, 'fill-opacity': 0.2,
                      stroke: color, transform: `rotate(${deg(p.ellipse.angle)} ${p.x} ${p.y})`,
                      ...stroke(1) }, g);
      const pose = el('g', { class: 'robot-pose', 'data-robot': id, 'data-x': p.x, 'data-y': p.y,
                             transform: `translate(${p.x} ${p.y}) rotate(${deg(p.theta)})` }, g);
      el('polygon', { points: '0.45,0 -0.25,0.25 -0.25,-0.25', fill: color, stroke: '#fff', ...stroke(1) }, pose);
    }
  }
}

function drawRobots(state) {
  const box = document.getElementById('robots');
  box.replaceChildren();
  for (const [id, robot] of Object.entries(state.robots)) {
    const card = document.createElement('div');
    card.className = 'robot-card';
    card.dataset.robot = id;
    const swatch = document.createElement('span');
    swatch.className = 'swatch';
    swatch.style.background = colorOf(id);
    card.appendChild(swatch);
    const p = robot.pose;
    const text = p
      ? `${id}: x ${p.x.toFixed(2)} m, y ${p.y.toFixed(2)} m, θ ${(p.theta * 180 / Math.PI).toFixed(1)}°, ` +
        `${p.status}, map v${robot.map ? robot.map.version : '-'} (${robot.map ? robot.map.lines.length : 0} walls)`
      : `${id}: no pose yet`;
    card.appendChild(document.createTextNode(text));
    box.appendChild(card);
  }
  document.getElementById('robots-summary').textContent =
    `${Object.keys(state.robots).length} robot(s)`;
}

function drawHealth(state) {
  const box = document.getElementById('health');
  box.replaceChildren();
  let robot = null;
  for (const s of state.services) {
    if (s.robot !== robot) {
      robot = s.robot;
      const h = document.createElement('h3');
      h.textContent = robot;
      box.appendChild(h);
    }
    const row = document.createElement('div');
    row.className = `service level-${s.level}`;
    row.dataset.robot = s.robot;
    row.dataset.service = s.service;
    row.dataset.level = s.level;
    const badge = document.createElement('span');
    badge.className = 'badge';
    badge.textContent = s.level === 'lost' ? `lost ${s.age_s.toFixed(0)} s` : s.state;
    const name = document.createElement('div');
    name.className = 'name';
    name.textContent = s.service.replace(/^mrslam-/, '');
    name.appendChild(badge);
    const detail = document.createElement('div');
    detail.className = 'detail';
    const parts = [`deadline misses ${s.deadline_misses}`, `late ${s.late}`, `dropped ${s.dropped}`];
    if (s.writers_lost.length) parts.push(`writers lost: ${s.writers_lost.join(', ')}`);
    if (s.message) parts.push(s.message);
    detail.textContent = parts.join(' · ');
    row.append(name, detail);
    box.appendChild(row);
  }
}

function render(state) {
  drawMap(state);
  drawRobots(state);
  drawHealth(state);
}

function connect() {
  const status = document.getElementById('connection');
  const events = new EventSource('/events');
  events.onopen = () => { status.dataset.state = 'open'; status.textContent = 'live'; };
  events.onerror = () => { status.dataset.state = 'lost'; status.textContent = 'reconnecting'; };
  events.onmessage = (e) => render(JSON.parse(e.data));
}

connect();
