// Shared helpers of the browser tests: Debian's headless chromium driven by playwright-core
// (never a downloaded browser), pages opened from file:// with every network request refused.
import { chromium } from 'playwright-core';
import { mkdirSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { execFileSync, spawnSync } from 'node:child_process';

export const CHROMIUM = process.env.SWARMFORM_CHROMIUM || '/usr/bin/chromium';

// Command-line arguments of every test file: SWARMFORM_BIN TEMP_DIR (ctest passes both).
export function testArgs() {
  const [bin, dir] = process.argv.slice(2);
  if (!bin || !dir) throw new Error('usage: node TEST.mjs SWARMFORM_BIN TEMP_DIR');
  return { bin, dir };
}

export function runSwarmform(bin, args, options = {}) {
  return execFileSync(bin, args, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'], ...options });
}

// Runs a check command whose exit code 1 means "the check failed" (not an error): returns
// its stdout for exit codes 0 and 1, throws for anything else.
export function runCheck(bin, args) {
  const r = spawnSync(bin, args, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
  if (r.status !== 0 && r.status !== 1) throw new Error(`${bin} ${args.join(' ')}: exit ${r.status}: ${r.stderr}`);
  return r.stdout;
}

export async function launch() {
  const profile = mkdtempSync(join(tmpdir(), 'swarmform-chromium-'));
  // A fresh profile directory per run (playwright passes it as --user-data-dir).
  const browser = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM,
    headless: true,
    viewport: { width: 1100, height: 900 },
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
           '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  return {
    browser,
    async close() {
      await browser.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}

// Opens an HTML file; collects console errors, page errors and every request that is not
// the page itself (a self-contained page makes none).
export async function openPage(browser, file, viewport = { width: 1100, height: 900 }) {
  const page = await browser.newPage();
  await page.setViewportSize(viewport);
  const errors = [];
  const requests = [];
  const url = pathToFileURL(file).href;
  page.on('console', (msg) => { if (msg.type() === 'error') errors.push(msg.text()); });
  page.on('pageerror', (err) => errors.push(String(err)));
  await page.route('**/*', (route) => {
    const u = route.request().url();
    if (u === url) return route.continue();
    requests.push(u);
    return route.abort();
  });
  await page.goto(url);
  await page.waitForSelector('body[data-ready="1"]', { timeout: 10000 });
  return { page, errors, requests };
}

// The variance of the luminance of a PNG screenshot, measured by drawing it into a canvas of
// a blank page (no extra npm packages).
export async function pngVariance(browser, png) {
  const page = await browser.newPage();
  const dataUrl = 'data:image/png;base64,' + png.toString('base64');
  const stats = await page.evaluate(async (src) => {
    const img = new Image();
    await new Promise((resolve, reject) => { img.onload = resolve; img.onerror = reject; img.src = src; });
    const canvas = document.createElement('canvas');
    canvas.width = img.width;
    canvas.height = img.height;
    const ctx = canvas.getContext('2d');
    ctx.drawImage(img, 0, 0);
    const d = ctx.getImageData(0, 0, img.width, img.height).data;
    let sum = 0, sum2 = 0, n = 0;
    const colours = new Set();
    for (let i = 0; i < d.length; i += 4) {
      const y = 0.299 * d[i] + 0.587 * d[i + 1] + 0.114 * d[i + 2];
      sum += y; sum2 += y * y; n++;
      if (colours.size < 64) colours.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
    }
    const mean = sum / n;
    return { width: img.width, height: img.height, variance: sum2 / n - mean * mean, colours: colours.size };
  }, dataUrl);
  await page.close();
  return stats;
}

export function tempDir(base, name) {
  mkdirSync(base, { recursive: true });
  return mkdtempSync(join(base, name + '-'));
}

// True when this build of swarmform has the subcommand (its own --help names it in Usage).
export function hasSubcommand(bin, name) {
  const r = spawnSync(bin, [name, '--help'], { encoding: 'utf8' });
  return r.status === 0 && new RegExp('Usage: \\S+ ' + name + '\\b').test(r.stdout);
}
