// Drives headless Chromium (Debian's /usr/bin/chromium) against a running mrslam-web:
//   node web_view_check.mjs URL KILL_PID SERVICE@ROBOT SCREENSHOT [DEADLINE_S] [ROBOTS]
// Checks that the map's lines are drawn, that each robot's pose (ROBOTS, comma-separated)
// moves, then kills KILL_PID (SIGKILL) and checks that the health entry of SERVICE of
// ROBOT turns red (lost) within DEADLINE_S; keeps a screenshot of the page after that. Prints ok:/FAIL: lines; exits 1
// on the first failure.
import puppeteer from 'puppeteer-core';

const [url, killPid, killEntry, screenshot, deadlineArg, robotsArg] = process.argv.slice(2);
const [killService, killRobot] = killEntry.split('@');
const deadline = Number(deadlineArg || 4);
const robots = (robotsArg || 'wheelchair').split(',');
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
function ok(what) { console.log(`ok: ${what}`); }
function fail(what) { console.log(`FAIL: ${what}`); process.exitCode = 1; throw new Error(what); }

// Waits up to `seconds` for `f()` (evaluated in the page) to be truthy; returns its value.
async function waitFor(page, seconds, f, ...args) {
  const end = Date.now() + seconds * 1000;
  for (;;) {
    const v = await page.evaluate(f, ...args);
    if (v) return v;
    if (Date.now() > end) return v;
    await sleep(100);
  }
}

const browser = await puppeteer.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  headless: true,
  // Root on a test machine: Chromium's sandbox needs user namespaces it may not have.
  args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage'],
});
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1280, height: 820 });
  const requests = [];
  page.on('request', (r) => requests.push(r.url()));
  await page.goto(url, { waitUntil: 'domcontentloaded', timeout: 20000 });
  ok(`page loaded from ${url}`);

  const lines = await waitFor(page, 40, () => document.querySelectorAll('#map line.landmark').length);
  if (!(lines > 0)) fail('no map lines drawn within 40 s');
  ok(`map lines drawn (${lines})`);
  const layers = await waitFor(page, 20, (n) => {
    const drawn = document.querySelectorAll('.robot-layer').length;
    return drawn >= n ? drawn : 0;
  }, robots.length);
  if (layers < robots.length) fail(`${layers} robots drawn, not ${robots.length}`);

  for (const robot of robots) {
    const posAt = () => page.evaluate((id) => {
      const g = document.querySelector(`.robot-pose[data-robot="${id}"]`);
      return g ? [Number(g.dataset.x), Number(g.dataset.y)] : null;
    }, robot);
    const first = await waitFor(page, 20, (id) => !!document.querySelector(`.robot-pose[data-robot="${id}"]`), robot)
      ? await posAt() : null;
    if (!first) fail(`${robot}: no pose drawn within 20 s`);
    let moved = 0;
    for (let i = 0; i < 30 && moved < 0.05; ++i) {
      await sleep(200);
      const now = await posAt();
      moved = Math.hypot(now[0] - first[0], now[1] - first[1]);
    }
    if (!(moved >= 0.05)) fail(`${robot}: the pose did not move in 6 s`);
    ok(`${robot}: the pose moves (${moved.toFixed(2)} m in at most 6 s)`);
    const drawn = await page.evaluate((id) => ({
      ellipse: !!document.querySelector(`.robot-layer[data-robot="${id}"] .pose-ellipse`),
      trajectory: !!document.querySelector(`.robot-layer[data-robot="${id}"] .trajectory`),
      points: document.querySelectorAll(`.robot-layer[data-robot="${id}"] .scan-point`).length,
    }), robot);
    if (!drawn.ellipse || !drawn.trajectory || drawn.points === 0) {
      fail(`${robot}: missing ellipse/trajectory/scan points ${JSON.stringify(drawn)}`);
    }
    ok(`${robot}: ellipse, trajectory and ${drawn.points} scan points drawn`);
  }

  const selector = `.service[data-service="${killService}"][data-robot="${killRobot}"]`;
  const before = await waitFor(page, 10, (s) => {
    const e = document.querySelector(s);
    return e && e.dataset.level === 'ok' ? e.dataset.level : null;
  }, selector);
  if (before !== 'ok') fail(`${killEntry}: not shown ok before the kill`);
  ok(`${killEntry}: shown ok`);
  const killedAt = Date.now();
  process.kill(Number(killPid), 'SIGKILL');
  const red = await waitFor(page, deadline + 2, (s) => {
    const e = document.querySelector(s);
    if (!e) return null;
    const color = getComputedStyle(e).borderLeftColor;
    return e.dataset.level === 'lost' ? color : null;
  }, selector);
  const after = (Date.now() - killedAt) / 1000;
  if (!red) fail(`${killEntry}: not shown lost ${after.toFixed(1)} s after SIGKILL`);
  if (red !== 'rgb(198, 40, 40)') fail(`${killEntry}: lost but drawn ${red}, not red`);
  if (after > deadline) fail(`${killEntry}: red after ${after.toFixed(1)} s, deadline ${deadline} s`);
  ok(`${killEntry}: red ${after.toFixed(1)} s after SIGKILL (deadline ${deadline} s)`);
  // The same service of the other robot is still heard.
  const otherRobots = robots.filter((r) => r !== killRobot);
  for (const r of otherRobots) {
    const level = await page.evaluate((sel) => {
      const e = document.querySelector(sel);
      return e ? e.dataset.level : null;
    }, `.service[data-service="${killService}"][data-robot="${r}"]`);
    if (level === 'lost' || level === null) fail(`${killService}@${r}: ${level} after ${killEntry} was killed`);
    ok(`${killService}@${r}: still ${level}`);
  }

  await page.screenshot({ path: screenshot, fullPage: true });
  ok(`screenshot ${screenshot}`);
  // A tablet held upright: the page fits its width (nothing to scroll sideways) and the
  // map keeps most of it.
  await page.setViewport({ width: 800, height: 1280, deviceScaleFactor: 1, isMobile: true, hasTouch: true });
  await sleep(600);
  const fit = await page.evaluate(() => ({
    overflow: document.documentElement.scrollWidth - window.innerWidth,
    map: document.getElementById('map').getBoundingClientRect().width / window.innerWidth,
  }));
  if (fit.overflow > 0) fail(`on a tablet the page is ${fit.overflow} px wider than the screen`);
  if (fit.map < 0.9) fail(`on a tablet the map takes ${(fit.map * 100).toFixed(0)} % of the width`);
  const tablet = screenshot.replace(/\.png$/, '_tablet.png');
  await page.screenshot({ path: tablet, fullPage: true });
  ok(`fits a tablet held upright (map ${(fit.map * 100).toFixed(0)} % of the width); screenshot ${tablet}`);
  const outside = requests.filter((u) => !u.startsWith(new URL(url).origin));
  if (outside.length) fail(`requests outside the base station: ${outside.join(' ')}`);
  ok('nothing loaded from outside the base station');
} catch (e) {
  if (!process.exitCode) { console.log(`FAIL: ${e.message}`); process.exitCode = 1; }
} finally {
  await browser.close();
}
