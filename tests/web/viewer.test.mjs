// Browser test of the web viewer: a real `doornav serve` on an ephemeral
// loopback port, Debian's chromium driven by playwright-core.
// Run: DOORNAV_BINARY=build/app/doornav node --test tests/web/

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import { mkdirSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const here = path.dirname(fileURLToPath(import.meta.url));
const repo = path.resolve(here, '..', '..');
const binary = process.env.DOORNAV_BINARY || path.join(repo, 'build', 'app', 'doornav');
const shots = process.env.DOORNAV_SCREENSHOT_DIR || path.join(repo, 'build', 'screenshots');
const chromiumPath = process.env.CHROMIUM || '/usr/bin/chromium';

let server;
let url;
let browser;

before(async () => {
  server = spawn(binary, ['serve', path.join(repo, 'maps', 'room-two-doors.scenario.json'),
                          '--port', '0', '--speed', '3', '--log-level', 'warn'],
                 { stdio: ['ignore', 'pipe', 'inherit'] });
  url = await new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error('server did not start')), 20000);
    let out = '';
    server.stdout.on('data', (chunk) => {
      out += chunk;
      const m = out.match(/http:\/\/127\.0\.0\.1:(\d+)\//);
      if (m) { clearTimeout(timer); resolve(m[0]); }
    });
    server.on('exit', (code) => reject(new Error(`server exited with ${code}`)));
  });
  browser = await chromium.launch({
    executablePath: chromiumPath,
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
           '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  mkdirSync(shots, { recursive: true });
});

after(async () => {
  if (browser) await browser.close();
  if (server) server.kill('SIGTERM');
});

async function openViewer(viewport) {
  const page = await browser.newPage({ viewport });
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(url);
  await page.waitForSelector('body[data-ready="1"]', { timeout: 20000 });
  return { page, errors };
}

test('moving a door from its slider changes its listed estimate within seconds', async () => {
  // First, while the robot still stands 3 m from the right door (it drives
  // away in the next test).
  const { page } = await openViewer({ width: 1400, height: 900 });
  const estimate = async () => (await page.textContent('#doors tr[data-door="right"] .est')).trim();
  const before = await estimate();
  await page.$eval('#doors tr[data-slider="right"] input', (el) => {
    el.value = '-1.2';
    el.dispatchEvent(new Event('change'));
  });
  await page.waitForFunction(() => /moving to/.test(document.getElementById('answer').textContent));
  // The true angle is listed at once, the estimate follows the laser.
  await page.waitForFunction(() => {
    const t = document.querySelector('#doors tr[data-door="right"] .true').textContent;
    return Math.abs(parseFloat(t) + 68.8) < 1.0;
  }, null, { timeout: 10000 });
  await page.waitForFunction(() => {
    const e = document.querySelector('#doors tr[data-door="right"] .est').textContent;
    return Math.abs(parseFloat(e) + 68.8) < 8.0;
  }, null, { timeout: 20000 });
  assert.notEqual(await estimate(), before);
  await page.screenshot({ path: path.join(shots, 'viewer-door.png') });
  await page.close();
});

test('the map is drawn, every door is listed, a clicked goal is planned and driven', async () => {
  const { page, errors } = await openViewer({ width: 1400, height: 900 });
  // Canvas pixels: not blank (map walls are dark, free space white).
  const stats = await page.evaluate(() => {
    const c = document.getElementById('map');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let dark = 0, light = 0;
    for (let i = 0; i < d.length; i += 4) {
      const v = (d[i] + d[i + 1] + d[i + 2]) / 3;
      if (v < 60) dark++; else if (v > 240) light++;
    }
    return { dark, light, total: d.length / 4 };
  });
  assert.ok(stats.dark > 2000, `dark pixels: ${stats.dark}`);
  assert.ok(stats.light > stats.total / 10, `light pixels: ${stats.light}`);
  // Every door of the session, each with a state.
  const doors = await page.$$eval('#doors tbody tr[data-door]', (rows) =>
    rows.map((r) => ({ id: r.dataset.door, state: r.querySelector('.badge')?.textContent })));
  assert.deepEqual(doors.map((d) => d.id), ['left', 'right']);
  for (const d of doors) assert.ok(['closed', 'partial', 'open'].includes(d.state), JSON.stringify(d));
  // Live: events arrive over SSE and the connection shows it.
  await page.waitForFunction(() => window.doornav.events >= 3, null, { timeout: 10000 });
  assert.equal(await page.textContent('#conn'), 'live');
  // Click a goal at (5, 1) in the corridor, drag east for its heading, send.
  const at = await page.evaluate(() => {
    const v = window.doornav.view, r = document.getElementById('map').getBoundingClientRect();
    return { x: r.left + v.ox + 5.0 * v.scale, y: r.top + v.oy - 1.0 * v.scale, s: v.scale };
  });
  await page.mouse.move(at.x, at.y);
  await page.mouse.down();
  await page.mouse.move(at.x + 40, at.y, { steps: 4 });
  await page.mouse.up();
  assert.match(await page.textContent('#goal-line'), /goal \(5\.\d\d, 1\.\d\d, 0°\)|goal \(4\.\d\d, 0\.\d\d/);
  await page.click('#send');
  await page.waitForFunction(() => /planned/.test(document.getElementById('answer').textContent),
                             null, { timeout: 15000 });
  await page.waitForFunction(() => window.doornav.state.path.waypoints.length >= 2, null, { timeout: 10000 });
  // It drives there: the estimate ends near the goal.
  await page.waitForFunction(() => {
    const p = window.doornav.state.pose.pose;
    return Math.hypot(p[0] - 5.0, p[1] - 1.0) < 0.4;
  }, null, { timeout: 60000 });
  await page.screenshot({ path: path.join(shots, 'viewer-desktop.png') });
  assert.deepEqual(errors, []);
  await page.close();
});

test('the viewer fits a phone screen', async () => {
  const { page } = await openViewer({ width: 390, height: 844 });
  const box = await page.$eval('#map', (c) => ({ w: c.clientWidth, h: c.clientHeight }));
  assert.ok(box.w >= 380 && box.h > 300, JSON.stringify(box));
  await page.screenshot({ path: path.join(shots, 'viewer-phone.png'), fullPage: true });
  await page.close();
});
