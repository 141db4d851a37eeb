// Browser tests of the report's story: every preset side by side, the comparison figures and
// the global section carry the same numbers as `swarmform global --format json` and the run
// directories (read here from the files, independently of the report), through the page's
// data block and its DOM. And the viewer opens a failed continuous trial where it failed.
// Usage: node story.test.mjs SWARMFORM_BIN TEMP_DIR
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, rmSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { spawnSync } from 'node:child_process';
import { launch, openPage, hasSubcommand, pngVariance, runCheck, runSwarmform, testArgs, tempDir } from './browser.mjs';

const { bin, dir: baseDir } = testArgs();
const PRESETS = ['baseline', 'alt1', 'alt2', 'alt3', 'alt4', 'alt4c'];
let work, chrome;

before(async () => {
  work = tempDir(baseDir, 'story');
  chrome = await launch();
});
after(async () => {
  if (chrome) await chrome.close();
  if (work) rmSync(work, { recursive: true, force: true });
});

// trials.csv as objects (the runner writes no quoted commas in these columns).
function readTrials(dir) {
  const [head, ...rows] = readFileSync(join(dir, 'trials.csv'), 'utf8').trim().split('\n');
  const cols = head.split(',');
  return rows.map((r) => Object.fromEntries(r.split(',').map((v, i) => [cols[i], v])));
}

// The share of trials per bin, computed here from the bin definition the page states.
function shares(values, trials, bins) {
  const p = new Array(bins.count).fill(0);
  for (const v of values) {
    if (bins.log && !(v > 0)) continue;
    const a = bins.log ? Math.log10(v) : v;
    let k = Math.floor((a - bins.lo) / bins.width + 1e-9);
    if (k < 0) continue;
    p[Math.min(k, bins.count - 1)] += 1 / trials;
  }
  return p;
}

function closeTo(a, b, what, eps = 1e-9) {
  assert.ok(Math.abs(a - b) <= eps * Math.max(1, Math.abs(b)), `${what}: ${a} instead of ${b}`);
}

test('a study of triangle4: the report carries the numbers of global --format json and of the run directories',
  async (t) => {
    for (const sub of ['global', 'grid', 'sim'])
      if (!hasSubcommand(bin, sub)) { t.skip(`swarmform ${sub} is not in this build`); return; }
    const pattern = 'triangle4';
    const global = {}, grid = {}, sim = {};
    const args = ['report', pattern, '--presets', 'all'];
    for (const v of PRESETS) {
      const file = join(work, `global-${v}.json`);
      const text = runCheck(bin, ['global', pattern, '--variant', v, '--show', '50', '--format', 'json']);
      global[v] = JSON.parse(text);
      writeFileSync(file, text);
      grid[v] = join(work, `grid-${v}`);
      runCheck(bin, ['grid', pattern, '--variant', v, '--trials', '60', '--seed', '3', '--quiet', '--out', grid[v]]);
      sim[v] = join(work, `sim-${v}`);
      runCheck(bin, ['sim', pattern, '--variant', v, '--trials', '4', '--seed', '2', '--trace', '--quiet',
                         '--time-limit', '1500', '--out', sim[v]]);
      args.push('--global-json', file, '--run', grid[v], '--run', sim[v]);
    }
    const out = join(work, 'study.html');
    args.push('--out', out);
    const printed = runSwarmform(bin, args);
    const { page, errors, requests } = await openPage(chrome.browser, out);
    assert.deepEqual(errors, [], 'console errors');
    assert.deepEqual(requests, [], 'the page fetched something');
    const data = await page.evaluate(() => window.report.data);

    // Every preset, in order, with its global document unchanged.
    assert.deepEqual(data.presets.map((p) => p.preset), PRESETS);
    for (const [i, v] of PRESETS.entries()) assert.deepEqual(data.presets[i].global, global[v], `global document of ${v}`);

    // The global section's table shows the documents' numbers.
    for (const v of PRESETS) {
      const g = global[v], row = `#global-table tr[data-preset="${v}"]`;
      const expected = { nodes: g.nodes, edges: g.edges, static: g.static.count, reaching: g.reachability.reaching,
        unreachable: g.reachability.unreachable, may_fail: g.reachability.may_fail, deadlocks: g.reachability.deadlocks,
        livelock_classes: g.reachability.livelock_classes, max_distance: g.reachability.max_distance,
        growth: g.expected_steps.growth.mean, uniform: g.expected_steps.uniform.mean, line: g.expected_steps.line.steps };
      for (const [key, value] of Object.entries(expected)) {
        const shown = JSON.parse(await page.getAttribute(`${row} td[data-key="${key}"]`, 'data-value'));
        assert.deepEqual(shown, value, `${v} ${key}`);
      }
      // The story table: formed from every start, and the exact expected steps.
      const forms = JSON.parse(await page.getAttribute(`#story-table tr[data-row="forms"] td[data-preset="${v}"]`, 'data-value'));
      assert.equal(forms, g.reachability.all_reach && g.static.only_desired && g.expected_steps.infinite_states === 0);
      const growth = JSON.parse(await page.getAttribute(`#story-table tr[data-row="exact:growth"] td[data-preset="${v}"]`,
                                                        'data-value'));
      assert.equal(growth, g.expected_steps.growth.mean);
      const formed = readTrials(grid[v]).filter((r) => r.outcome === 'formed').length;
      assert.equal(Number(await page.getAttribute(`#story-table tr[data-row="grid:formed"] td[data-preset="${v}"]`,
                                                  'data-value')), formed);
    }

    // The comparison: per preset, the share of trials per bin equals what the run directory's
    // trials.csv gives with the bins the page states; the marker is the exact expected steps.
    for (const [kind, dirs, measure] of [['grid', grid, 'steps'], ['sim', sim, 'time_s']]) {
      for (const axis of ['linear', 'log']) {
        const fig = data.comparison[kind][axis];
        assert.deepEqual(fig.series.map((s) => s.name), PRESETS, `${kind} ${axis} series`);
        const svg = `#comparison-${kind} .figure[data-axis="${axis}"] svg.overlay`;
        assert.equal(Number(await page.getAttribute(svg, 'data-width')), fig.bins.width);
        assert.equal(Number(await page.getAttribute(svg, 'data-bins')), fig.bins.count);
        assert.match(await page.textContent(svg), /bin width/);
        for (const [i, v] of PRESETS.entries()) {
          const rows = readTrials(dirs[v]);
          const values = rows.filter((r) => r.outcome === 'formed').map((r) => Number(r[measure]));
          const s = fig.series[i];
          assert.equal(s.trials, rows.length, `${kind} ${v} trials`);
          assert.equal(s.values, values.length, `${kind} ${v} formed`);
          const mine = shares(values, rows.length, fig.bins);
          s.probability.forEach((p, k) => closeTo(p, mine[k], `${kind} ${axis} ${v} bin ${k}`, 1e-12));
          closeTo(s.probability.reduce((a, b) => a + b, 0), values.length / rows.length, `${kind} ${v} total share`);
          if (kind === 'grid') {
            assert.equal(s.marker, global[v].expected_steps.growth.mean, `${v} marker`);
            closeTo(Number(await page.getAttribute(`${svg} line.marker[data-series="${v}"]`, 'data-value')),
                    global[v].expected_steps.growth.mean, `${v} marker drawn`);
          }
          assert.equal(await page.locator(`${svg} path.series[data-series="${v}"]`).count(), 1);
        }
      }
    }

    // The paper: the local proof of the paper's triangle differs, and report prints the same line.
    const local = data.paper.find((c) => c.claim === 'local-proof-triangle4');
    assert.ok(local && local.differs, 'the local proof of triangle4 is a difference from the paper');
    assert.equal(await page.locator('#paper-differences li[data-claim="local-proof-triangle4"]').count(), 1);
    assert.ok(printed.includes(local.line), 'report prints the difference line');

    // Graphs: one neighbourhood per desired state, chosen from a menu; witness subgraphs drawn.
    const desired = data.rules.desired;
    assert.equal(await page.locator('#graph-around svg.graph').count(), desired.length);
    assert.equal(await page.locator('#graph-around .graph-figure:not([hidden])').count(), 1);
    await page.selectOption('select.graph-state[data-target="graph-around"]', String(desired[2]));
    assert.equal(await page.getAttribute('#graph-around .graph-figure:not([hidden])', 'data-state'), String(desired[2]));
    for (const w of data.graphs.witnesses) {
      const svg = `#witness-graphs .graph-figure[data-condition="${w.condition}"] svg.graph`;
      assert.equal(Number(await page.getAttribute(svg, 'data-nodes')), w.graph.nodes.length);
      assert.equal(await page.getAttribute(svg, 'data-capped'), w.graph.capped ? '1' : '0');
    }
    assert.ok(data.graphs.witnesses.length >= 2, 'triangle4 fails conditions 3 and 4: their witnesses are drawn');

    // Run sections: no mean over all trials, one configuration table per run, collapsed.
    assert.equal(await page.locator('tr[data-row="all"]').count(), 0);
    assert.equal(await page.locator('details.configuration').count(), 2 * PRESETS.length);
    assert.equal(await page.locator('details.configuration[open]').count(), 0);
    const stats = await pngVariance(chrome.browser, await page.screenshot({ fullPage: false }));
    assert.ok(stats.variance > 100 && stats.colours >= 8, 'screenshot not blank');
    await page.close();
  });

test('a report refuses a run or a global document of another pattern or behaviour', (t) => {
  if (!hasSubcommand(bin, 'grid') || !hasSubcommand(bin, 'global')) { t.skip('grid/global not in this build'); return; }
  const run = join(work, 'grid-line5');
  runCheck(bin, ['grid', 'line5', '--trials', '3', '--seed', '1', '--quiet', '--out', run]);
  let r = spawnSync(bin, ['report', 'triangle4', '--run', run, '--out', join(work, 'x.html')], { encoding: 'utf8' });
  assert.equal(r.status, 2);
  assert.match(r.stderr, /another pattern/);
  const file = join(work, 'global-alt3.json');
  writeFileSync(file, runCheck(bin, ['global', 'triangle4', '--variant', 'alt3', '--format', 'json']));
  r = spawnSync(bin, ['report', 'triangle4', '--global-json', file, '--out', join(work, 'x.html')], { encoding: 'utf8' });
  assert.equal(r.status, 2);
  assert.match(r.stderr, /under alt3; this report shows baseline/);
});

test('the viewer opens a failed continuous trial at the moment it failed, with the broken link', async () => {
  const trace = join(process.cwd(), 'tests/data/traces/continuous-separated.jsonl');
  const lines = readFileSync(trace, 'utf8').trim().split('\n').map((l) => JSON.parse(l));
  const end = lines[lines.length - 1], frames = lines.filter((l) => l.t !== undefined);
  const failureFrame = frames.map((f) => f.t <= end.separation.time_s + 1e-9).lastIndexOf(true);
  const out = join(work, 'separated.html');
  runSwarmform(bin, ['view', trace, '--out', out]);
  const { page, errors, requests } = await openPage(chrome.browser, out);
  assert.deepEqual(errors, []);
  assert.deepEqual(requests, []);
  assert.equal(await page.evaluate(() => window.viewer.frame()), failureFrame, 'opens at the failure');
  assert.equal(await page.getAttribute('body', 'data-failure-frame'), String(failureFrame));
  assert.deepEqual(await page.evaluate(() => window.viewer.brokenLink()), end.separation.link);
  // The broken link joins the two robots where they are, in every frame.
  const [a, b] = end.separation.link;
  for (const f of [0, failureFrame]) {
    await page.evaluate((i) => window.viewer.goTo(i), f);
    const line = await page.$eval('#broken-link', (l) => [l.x1.baseVal.value, l.y1.baseVal.value, l.x2.baseVal.value, l.y2.baseVal.value]);
    const ca = await page.$eval(`circle.robot[data-robot="${a}"]`, (c) => [c.cx.baseVal.value, c.cy.baseVal.value]);
    const cb = await page.$eval(`circle.robot[data-robot="${b}"]`, (c) => [c.cx.baseVal.value, c.cy.baseVal.value]);
    assert.deepEqual(line, [...ca, ...cb]);
    const len = Math.hypot(frames[f].pos[a][0] - frames[f].pos[b][0], frames[f].pos[a][1] - frames[f].pos[b][1]);
    closeTo(Number(await page.getAttribute('#broken-link', 'data-length')), len, 'link length', 1e-3);
  }
  // The length over time is drawn with one point per history entry; the button returns to the failure.
  const points = await page.$eval('#link-length', (p) => p.points.numberOfItems);
  assert.equal(points, end.separation.length_history.length);
  assert.match(await page.textContent('#failure-text'), new RegExp(`robots ${a} and ${b} broke`));
  await page.click('#to-failure');
  assert.equal(await page.evaluate(() => window.viewer.frame()), failureFrame);
  await page.close();
});

test('a real separated sim trial: the viewer opens where the simulator says the link broke', async (t) => {
  if (!hasSubcommand(bin, 'sim')) { t.skip('swarmform sim is not in this build'); return; }
  const run = join(work, 'sim-triangle9');
  runCheck(bin, ['sim', 'triangle9', '--trials', '3', '--seed', '1', '--trace', '--quiet', '--out', run]);
  const separated = readTrials(run).find((r) => r.outcome === 'separated');
  if (!separated) { t.skip('no trial of this batch separated (the model may have changed): nothing to open'); return; }
  const trace = join(run, 'traces', `trial-${separated.trial}.jsonl`);
  const lines = readFileSync(trace, 'utf8').trim().split('\n').map((l) => JSON.parse(l));
  const end = lines[lines.length - 1];
  assert.ok(end.separation, 'a separated trial has a separation record');
  assert.equal(separated.broken_link, end.separation.link.join('-'), 'trials.csv and the trace name the same link');
  const out = join(work, 'real-separated.html');
  runSwarmform(bin, ['view', trace, '--out', out]);
  const { page, errors } = await openPage(chrome.browser, out);
  assert.deepEqual(errors, []);
  assert.deepEqual(await page.evaluate(() => window.viewer.brokenLink()), end.separation.link);
  const frame = await page.evaluate(() => window.viewer.frame());
  const times = lines.filter((l) => l.t !== undefined).map((l) => l.t);
  assert.ok(times[frame] <= end.separation.time_s + 1e-9 && (frame + 1 === times.length || times[frame + 1] > end.separation.time_s),
            `frame ${frame} at ${times[frame]} s is the frame of the break at ${end.separation.time_s} s`);
  await page.close();
});
