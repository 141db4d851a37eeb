// Browser tests of `swarmform view`: hand-written traces (tests/data/traces, per
// docs/trace-format.md) and, when this build has `swarmform grid`, a trace of a real run.
// Usage: node view.test.mjs SWARMFORM_BIN TEMP_DIR
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, readdirSync, rmSync, existsSync, writeFileSync } from 'node:fs';
import { join, dirname, basename } from 'node:path';
import { fileURLToPath } from 'node:url';
import { launch, openPage, hasSubcommand, pngVariance, runCheck, runSwarmform, testArgs, tempDir } from './browser.mjs';

const { bin, dir: baseDir } = testArgs();
const here = dirname(fileURLToPath(import.meta.url));
const traces = join(here, '..', '..', 'tests', 'data', 'traces');
let work, chrome;

before(async () => {
  work = tempDir(baseDir, 'view');
  chrome = await launch();
});
after(async () => {
  if (chrome) await chrome.close();
  if (work) rmSync(work, { recursive: true, force: true });
});

// What the trace file itself says, read independently of swarmform.
function readTrace(file) {
  const records = readFileSync(file, 'utf8').split('\n').filter((l) => l.trim()).map((l) => JSON.parse(l));
  const header = records[0], end = records[records.length - 1];
  if (header.kind === 'grid') {
    const moves = records.filter((r) => r.step !== undefined);
    return { header, end, frames: moves.length + 1, final: end.final, robots: header.start.length };
  }
  const frames = records.filter((r) => r.t !== undefined);
  return { header, end, frames: frames.length, final: frames[frames.length - 1].pos, robots: header.robots };
}

const sortCells = (cells) => cells.map((c) => c.join(',')).sort();

// Grid cells: the same set of cells. Continuous positions: robot by robot within 1 mm (the
// page keeps 3 decimals of the trace's metres).
function assertSamePositions(actual, expected, message) {
  assert.equal(actual.length, expected.length, message);
  if (expected.flat().every(Number.isInteger)) {
    assert.deepEqual(sortCells(actual), sortCells(expected), message);
    return;
  }
  actual.forEach((p, i) => {
    assert.ok(Math.abs(p[0] - expected[i][0]) <= 1e-3 + 1e-9 && Math.abs(p[1] - expected[i][1]) <= 1e-3 + 1e-9,
              `${message}: robot ${i} at ${p} instead of ${expected[i]}`);
  });
}

function view(traceFile) {
  const out = join(work, basename(traceFile, '.jsonl') + '.html');
  runSwarmform(bin, ['view', traceFile, '--out', out]);
  return out;
}

async function checkViewer(traceFile) {
  const expected = readTrace(traceFile);
  const html = view(traceFile);
  const { page, errors, requests } = await openPage(chrome.browser, html);
  try {
    assert.deepEqual(errors, [], 'console errors');
    assert.deepEqual(requests, [], 'the page fetched something');
    const frameCount = await page.evaluate(() => window.viewer.frameCount);
    assert.equal(frameCount, expected.frames, 'frame count equals the trace');
    assert.equal(await page.getAttribute('body', 'data-frame-count'), String(expected.frames));
    assert.equal(await page.evaluate(() => window.viewer.robots), expected.robots);
    // The start frame shows the start arrangement (grid) / the first frame (continuous).
    const first = await page.evaluate(() => window.viewer.currentPositions());
    const start = expected.header.kind === 'grid' ? expected.header.start
      : readFileSync(traceFile, 'utf8').split('\n').filter((l) => l.includes('"t"')).map((l) => JSON.parse(l))[0].pos;
    assertSamePositions(first, start, 'first frame');
    // Scrub with the range slider to the last frame: the final arrangement.
    await page.locator('#scrub').fill(String(expected.frames - 1));
    assert.equal(await page.getAttribute('body', 'data-frame'), String(expected.frames - 1));
    const last = await page.evaluate(() => window.viewer.currentPositions());
    assertSamePositions(last, expected.final, 'last frame shows the final arrangement');
    assert.match(await page.textContent('#outcome'), new RegExp('end: ' + expected.end.end));
    // Step buttons move one frame; goTo goes back to the start and replays correctly.
    await page.click('#step-back');
    assert.equal(await page.evaluate(() => window.viewer.frame()), expected.frames - 2);
    await page.click('#step-forward');
    assert.equal(await page.evaluate(() => window.viewer.frame()), expected.frames - 1);
    await page.evaluate(() => window.viewer.goTo(0));
    assertSamePositions(await page.evaluate(() => window.viewer.currentPositions()), start, 'back at the start');
    // Play at the highest speed runs to the end and stops (long traces: play a moment from the
    // end, so the test stays fast).
    await page.selectOption('#speed', '1000');
    if (expected.frames > 3000) await page.evaluate((n) => window.viewer.goTo(n - 1000), expected.frames);
    await page.click('#play');
    await page.waitForFunction((n) => window.viewer.frame() === n - 1 && !window.viewer.isPlaying(), expected.frames,
                               { timeout: 20000 });
    assertSamePositions(await page.evaluate(() => window.viewer.currentPositions()), expected.final, 'after playing');
    // A screenshot that is not blank: many colours and a real spread of brightness.
    const png = await page.screenshot();
    const stats = await pngVariance(chrome.browser, png);
    assert.ok(stats.width > 100 && stats.height > 100, 'screenshot size');
    assert.ok(stats.variance > 100, `screenshot luminance variance ${stats.variance} too small (blank page?)`);
    assert.ok(stats.colours >= 8, `only ${stats.colours} colours in the screenshot`);
    assert.deepEqual(errors, [], 'console errors after playing');
    return { page, expected };
  } catch (e) {
    await page.close();
    throw e;
  }
}

test('grid trace: frames, scrub to the final arrangement, play, screenshot', async () => {
  const { page } = await checkViewer(join(traces, 'grid-triangle4.jsonl'));
  // triangle4 formed: every robot of the last frame is in a desired state.
  assert.deepEqual(await page.evaluate(() => window.viewer.currentClasses()), ['desired', 'desired', 'desired', 'desired']);
  // The start (a line of 4) has no desired robot: ends of a line are not desired states of the triangle.
  await page.evaluate(() => window.viewer.goTo(0));
  assert.ok(!(await page.evaluate(() => window.viewer.currentClasses())).includes('desired'));
  await page.close();
});

test('continuous trace: frames, scrub to the last frame, time shown, screenshot', async () => {
  const { page, expected } = await checkViewer(join(traces, 'continuous-triangle4.jsonl'));
  const lastT = expected.end.time_s;
  assert.match(await page.textContent('#frame-label'), new RegExp('t = ' + lastT.toFixed(2)));
  assert.equal(await page.locator('#scene circle.robot').count(), expected.robots);
  await page.close();
});

test('a different trace gives a different page', async () => {
  const a = readFileSync(view(join(traces, 'grid-triangle4.jsonl')), 'utf8');
  const bFile = join(traces, 'grid-line5.jsonl');
  const { page, expected } = await checkViewer(bFile);
  const b = readFileSync(join(work, 'grid-line5.html'), 'utf8');
  assert.notEqual(a, b);
  assert.equal(expected.frames, 3);
  assert.equal(await page.locator('#scene circle.robot').count(), 5);
  assert.match(await page.textContent('#frame-label'), /step 2 of 2/);
  await page.close();
});

test('a trace of a real swarmform grid run', async (t) => {
  if (!hasSubcommand(bin, 'grid')) {
    t.skip('swarmform grid --trace is not in this build');
    return;
  }
  const run = join(work, 'grid-run');
  runCheck(bin, ['grid', 'triangle4', '--trials', '2', '--seed', '3', '--trace', '--out', run]);
  const traceDir = join(run, 'traces');
  assert.ok(existsSync(traceDir), 'grid --trace wrote traces/');
  const files = readdirSync(traceDir).filter((f) => f.endsWith('.jsonl')).sort();
  assert.ok(files.length >= 1);
  const { page } = await checkViewer(join(traceDir, files[0]));
  await page.close();
});

test('a trace of a real swarmform sim run', async (t) => {
  if (!hasSubcommand(bin, 'sim')) {
    t.skip('swarmform sim is not in this build');
    return;
  }
  const run = join(work, 'sim-run');
  runCheck(bin, ['sim', 'triangle4', '--trials', '1', '--seed', '1', '--trace', '--out', run]);
  const file = join(run, 'traces', 'trial-0.jsonl');
  assert.ok(existsSync(file), 'sim --trace wrote traces/trial-0.jsonl');
  const { page, expected } = await checkViewer(file);
  assert.equal(await page.evaluate(() => window.viewer.kind), 'continuous');
  // The classes of the last frame follow the state ids the simulator recorded.
  const lastStates = readFileSync(file, 'utf8').split('\n').filter((l) => l.includes('"t"')).map((l) => JSON.parse(l)).pop().state;
  const classes = await page.evaluate(() => window.viewer.currentClasses());
  if (expected.end.end === 'formed') assert.deepEqual(classes, lastStates.map(() => 'desired'));
  await page.close();
});

test('follow camera keeps a wandering swarm in view', async () => {
  // Two robots leapfrogging East for 40 cells: the swarm is 2 cells wide, its path 40.
  const lines = [JSON.stringify({ kind: 'grid', version: 1, trial: 0, seed: 0, pattern: [[0, 0], [1, 0]], layout: 'moore',
                                  behaviour: 'baseline', start: [[0, 0], [1, 0]] })];
  const pos = [[0, 0], [1, 0]];
  let step = 0, west = 0;
  for (let k = 0; k < 40; k++) {
    const [x] = pos[west];
    lines.push(JSON.stringify({ step: ++step, robot: west, from: [x, 0], to: [x + 1, 1], action: 1 }));
    lines.push(JSON.stringify({ step: ++step, robot: west, from: [x + 1, 1], to: [x + 2, 0], action: 3 }));
    pos[west] = [x + 2, 0];
    west = 1 - west;
  }
  lines.push(JSON.stringify({ end: 'formed', steps: step, final: pos }));
  const file = join(work, 'leapfrog.jsonl');
  writeFileSync(file, lines.join('\n') + '\n');
  const { page, errors } = await openPage(chrome.browser, view(file));
  assert.deepEqual(errors, []);
  assert.equal(await page.evaluate(() => window.viewer.following()), true);
  for (let f = 0; f < step + 1; f += 7) {
    await page.evaluate((i) => window.viewer.goTo(i), f);
    const inside = await page.evaluate(() => {
      const r = document.querySelector('#scene > rect').getBBox();
      return Array.from(document.querySelectorAll('#scene circle.robot')).every((c) => {
        const x = Number(c.getAttribute('cx')), y = Number(c.getAttribute('cy'));
        return x > r.x && x < r.x + r.width && y > r.y && y < r.y + r.height;
      });
    });
    assert.ok(inside, `a robot is outside the picture at frame ${f}`);
  }
  // Following shows a window around the swarm: at the last frame x = 0 is out of the picture,
  // and the robots are drawn larger than when the whole path (x = 0 .. 41) is shown.
  await page.evaluate((i) => window.viewer.goTo(i), step);
  const ticks = async () => page.$$eval('#scene text.xtick', (t) => t.map((e) => e.textContent));
  const radius = async () => Number(await page.getAttribute('#scene circle.robot', 'r'));
  assert.ok(!(await ticks()).includes('0'), 'x = 0 is still shown while following');
  const rFollow = await radius();
  await page.uncheck('#follow');
  assert.equal(await page.evaluate(() => window.viewer.following()), false);
  assert.ok((await ticks()).includes('0'));
  assert.ok(rFollow > 1.5 * (await radius()), 'the follow window is not smaller than the whole path');
  await page.close();
});

test('view --policy: each move\'s probability and its state\'s policy row', async (t) => {
  if (!hasSubcommand(bin, 'grid') || !hasSubcommand(bin, 'optimise')) {
    t.skip('swarmform grid / optimise are not in this build');
    return;
  }
  const policyFile = join(work, 'policy-t4.json');
  runCheck(bin, ['optimise', 'triangle4', '--max-iterations', '3', '--quiet', '--out', policyFile]);
  const run = join(work, 'grid-policy-run');
  runCheck(bin, ['grid', 'triangle4', '--trials', '1', '--seed', '5', '--trace', '--policy', policyFile, '--quiet', '--out', run]);
  const traceFile = join(run, 'traces', 'trial-0.jsonl');
  const html = join(work, 'policy-view.html');
  runSwarmform(bin, ['view', traceFile, '--policy', policyFile, '--out', html]);
  // What the files say, read independently: the policy's probability of each (state, action)
  // and the trace's moves with their recorded actions.
  const policy = JSON.parse(readFileSync(policyFile, 'utf8'));
  const prob = new Map();
  for (const st of policy.states) for (const a of st.actions) prob.set(`${st.state}:${a.action}`, a.probability);
  const moves = readFileSync(traceFile, 'utf8').split('\n').filter((l) => l.includes('"step"')).map((l) => JSON.parse(l));
  assert.ok(moves.length >= 2, 'the trial moved');
  const { page, errors, requests } = await openPage(chrome.browser, html);
  try {
    assert.deepEqual(errors, [], 'console errors');
    assert.deepEqual(requests, [], 'the page fetched something');
    assert.equal(await page.isVisible('#policy-info'), true, 'the policy panel is shown');
    assert.match(await page.textContent('#policy-info'), /no move yet/);
    assert.equal(await page.evaluate(() => window.viewer.policyInfo()), null);
    for (const i of [1, 2, moves.length]) {
      await page.evaluate((k) => window.viewer.goTo(k), i);
      const info = await page.evaluate(() => window.viewer.policyInfo());
      const m = moves[i - 1];
      assert.equal(info.robot, m.robot, `move ${i}: the moving robot`);
      assert.equal(info.action, m.action, `move ${i}: the action of the trace`);
      const expected = prob.get(`${info.state}:${info.action}`);
      assert.ok(expected !== undefined, `move ${i}: state ${info.state} action ${info.action} is in the policy file`);
      assert.ok(Math.abs(info.probability - expected) <= 1e-6, `move ${i}: probability ${info.probability} vs ${expected}`);
      const sum = info.row.reduce((s, r) => s + r.probability, 0);
      assert.ok(Math.abs(sum - 1) <= 1e-5, `move ${i}: the state's row sums to 1 (${sum})`);
      assert.ok(info.row.some((r) => r.action === info.action), 'the chosen action is in the row');
      const text = await page.textContent('#policy-move');
      assert.match(text, new RegExp(`move ${i}: robot ${m.robot} in state ${info.state} moved ${info.label} with probability`));
      assert.equal(await page.locator('#policy-info tr.chosen').count(), 1, 'the chosen action is marked');
    }
  } finally {
    await page.close();
  }
  // Without --policy the page has no policy panel content.
  const plain = join(work, 'policy-view-plain.html');
  runSwarmform(bin, ['view', traceFile, '--out', plain]);
  const { page: p2, errors: e2 } = await openPage(chrome.browser, plain);
  assert.deepEqual(e2, []);
  assert.equal(await p2.isVisible('#policy-info'), false);
  await p2.close();
});
