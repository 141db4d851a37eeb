// Browser tests of `swarmform report`: pattern reports (two patterns: the page follows the
// data) and a run-directory report (a synthetic run directory, and a real `swarmform grid`
// run when this build has the grid simulator).
// Usage: node report.test.mjs SWARMFORM_BIN TEMP_DIR
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, writeFileSync, mkdirSync, rmSync } from 'node:fs';
import { join } from 'node:path';
import { launch, openPage, hasSubcommand, pngVariance, runCheck, runSwarmform, testArgs, tempDir } from './browser.mjs';

const { bin, dir: baseDir } = testArgs();
let work, chrome;

before(async () => {
  work = tempDir(baseDir, 'report');
  chrome = await launch();
});
after(async () => {
  if (chrome) await chrome.close();
  if (work) rmSync(work, { recursive: true, force: true });
});

async function loadReport(args, name) {
  const out = join(work, name + '.html');
  runSwarmform(bin, ['report', ...args, '--out', out]);
  const opened = await openPage(chrome.browser, out);
  assert.deepEqual(opened.errors, [], 'console errors');
  assert.deepEqual(opened.requests, [], 'the page fetched something');
  return { ...opened, html: readFileSync(out, 'utf8') };
}

async function notBlank(page) {
  const stats = await pngVariance(chrome.browser, await page.screenshot({ fullPage: true }));
  assert.ok(stats.variance > 100, `screenshot luminance variance ${stats.variance} too small`);
  assert.ok(stats.colours >= 8, `only ${stats.colours} colours`);
}

test('pattern report: drawn from the rules of the pattern, different for another pattern', async () => {
  const seen = {};
  for (const pattern of ['triangle4', 'triangle9']) {
    // What `swarmform rules --format json` says, independently of the report.
    const rules = JSON.parse(runSwarmform(bin, ['rules', pattern, '--format', 'json']));
    const { page, html } = await loadReport([pattern], pattern);
    assert.equal(await page.locator('#desired-states svg.state').count(), rules.desired.length);
    const ids = await page.$$eval('#desired-states svg.state', (s) => s.map((e) => Number(e.dataset.state)));
    assert.deepEqual(ids, rules.desired);
    assert.equal(await page.locator('#pattern-figure circle.robot').count(), rules.pattern.robots);
    assert.equal(await page.textContent('#rule-counts tr[data-count="blocked"] td.num'), String(rules.counts.blocked));
    assert.equal(await page.textContent('#rule-counts tr[data-count="active"] td.num'), String(rules.counts.active));
    assert.equal(await page.locator('#blocked-states svg.state').count(), rules.blocked.length);
    const data = await page.evaluate(() => window.report.data);
    assert.deepEqual(data.rules.counts, rules.counts);
    // Sections whose producer is missing say so; present ones draw a table.
    for (const [id, part] of [['proof', data.proof], ['uniqueness', data.unique]]) {
      if (part.unavailable) assert.match(await page.textContent(`#${id} .unavailable`), /not available/);
      else assert.equal(await page.locator(`#${id} .unavailable`).count(), 0);
    }
    await notBlank(page);
    seen[pattern] = html;
    await page.close();
  }
  assert.notEqual(seen.triangle4, seen.triangle9);
});

test('report with proof and uniqueness documents draws their witnesses', async () => {
  // Documents in the shapes the producers write (states by id, arrangements as cells / ASCII).
  const proof = { conclusion: 'not proven', conditions: [
    { name: 'lemma1', status: 'holds' },
    { name: 'theorem3', status: 'fails', witness: { state: 12, unreachable_cells: [[1, 1]] } } ] };
  const unique = { outcome: 'desired pattern possible (with others)', robots: 4, arrangements: 3,
    counter_examples: [{ ascii: ['##', '##'] }, { cells: [[0, 0], [1, 0], [2, 0], [3, 0]] }] };
  writeFileSync(join(work, 'proof.json'), JSON.stringify(proof));
  writeFileSync(join(work, 'unique.json'), JSON.stringify(unique));
  const { page } = await loadReport(['triangle4', '--proof-json', join(work, 'proof.json'), '--unique-json',
                                     join(work, 'unique.json')], 'with-docs');
  assert.equal(await page.locator('#proof-table tr[data-condition]').count(), 2);
  assert.equal(await page.getAttribute('#proof-table tr[data-condition="theorem3"]', 'data-status'), 'fails');
  assert.equal(await page.locator('#proof-table tr[data-condition="theorem3"] svg.state[data-state="12"]').count(), 1);
  assert.equal(await page.locator('#counter-examples svg.cells').count(), 2);
  assert.equal(await page.locator('#counter-examples svg.cells').first().getAttribute('data-robots'), '4');
  assert.match(await page.textContent('#unique-outcome'), /with others/);
  await page.close();
});

test('uniqueness section: the counter-examples of swarmform unique, drawn', async (t) => {
  if (!hasSubcommand(bin, 'unique')) {
    t.skip('swarmform unique is not in this build');
    return;
  }
  // line5 under alt3 has static arrangements other than the line (found by swarmform unique).
  const unique = JSON.parse(runCheck(bin, ['unique', 'line5', '--variant', 'alt3', '--format', 'json']));
  const { page } = await loadReport(['line5', '--variant', 'alt3'], 'line5-alt3');
  const total = unique.counter_examples_total;
  assert.ok(total > 0, 'line5 alt3 was expected to have counter-examples');
  assert.equal(await page.getAttribute('#counter-examples', 'data-total'), String(total));
  assert.equal(await page.locator('#counter-examples svg.cells').count(), Math.min(total, 60));
  assert.equal(await page.textContent('#unique-outcome'), unique.outcome);
  // Each drawn arrangement has the robots of the search's arrangement.
  const robots = await page.$$eval('#counter-examples svg.cells', (s) => s.map((e) => Number(e.dataset.robots)));
  assert.deepEqual(robots, unique.counter_examples.slice(0, 60).map((c) => c.cells.length));
  await page.close();
  // Under baseline the line is unique: no counter-example drawn.
  const base = await loadReport(['line5'], 'line5-baseline');
  assert.equal(await base.page.getAttribute('#counter-examples', 'data-count'), '0');
  assert.match(await base.page.textContent('#unique-outcome'), /unique/);
  await base.page.close();
});

test('proof section: the verdicts and witnesses of swarmform prove, drawn', async (t) => {
  if (!hasSubcommand(bin, 'prove')) {
    t.skip('swarmform prove is not in this build');
    return;
  }
  for (const variant of ['baseline', 'alt3']) {
    const proof = JSON.parse(runCheck(bin, ['prove', 'triangle9', '--variant', variant, '--format', 'json']));
    const { page } = await loadReport(['triangle9', '--variant', variant], 'proof-' + variant);
    assert.equal(await page.locator('#proof-table tr[data-condition]').count(), proof.conditions.length);
    for (const c of proof.conditions) {
      const row = `#proof-table tr[data-condition="${c.id}"]`;
      assert.equal(await page.getAttribute(row, 'data-status'), c.verdict, c.id);
      // Every witness's states are drawn, in order.
      const drawn = await page.$$eval(`${row} .witness`, (ws) => ws.map((w) =>
        Array.from(w.querySelectorAll(':scope > .figures svg.state')).map((s) => Number(s.dataset.state))));
      assert.deepEqual(drawn, c.witnesses.map((w) => w.states), `witness states of ${c.id}`);
      if (c.witnesses.some((w) => w.drawing))
        assert.ok(await page.locator(`${row} svg.charmap`).count() >= 1, `character map of ${c.id}`);
    }
    assert.equal(await page.getAttribute('#proof-verdict', 'class'), proof.proven ? 'holds' : 'fails');
    await page.close();
  }
});

function writeSyntheticRun(dir) {
  mkdirSync(dir, { recursive: true });
  writeFileSync(join(dir, 'manifest.json'), JSON.stringify({ tool: 'swarmform', version: 'test', command: 'grid',
    configuration: { pattern: ['.#.', '###'], variant: 'baseline' }, master_seed: 11, trials: 4, threads: 1 }));
  writeFileSync(join(dir, 'trials.csv'),
    'trial,seed,outcome,steps,wall_s\n0,1,formed,12,0.1\n1,2,formed,30,0.1\n2,3,stuck,7,0.1\n3,4,formed,18,0.1\n');
  writeFileSync(join(dir, 'summary.json'), JSON.stringify({ trials: 4, outcomes: { formed: 3, stuck: 1 },
    measure: 'steps', success_outcome: 'formed',
    formed: { count: 3, mean: 20, median: 18, q1: 15, q3: 24, p95: 29.4, max: 30, min: 12 },
    all: { count: 4, mean: 16.75, median: 15, q1: 10.75, q3: 21, p95: 28.2, max: 30, min: 7 } }));
}

test('run directory report: configuration, summary, histogram, trials', async () => {
  const run = join(work, 'synthetic-run');
  writeSyntheticRun(run);
  const { page } = await loadReport([run], 'run');
  assert.equal(await page.textContent('#outcomes tr[data-outcome="formed"] td.num'), '3');
  assert.equal(await page.textContent('#outcomes tr[data-outcome="stuck"] td.num'), '1');
  const medians = await page.$$eval('#distribution tr[data-row] td.num', (t) => t.map((e) => e.textContent));
  assert.ok(medians.includes('18') && medians.includes('29.4'));
  assert.equal(await page.locator('#trials tr').count(), 5);
  // No steps.svg: the report draws the histogram from trials.csv, with labelled axes.
  assert.equal(await page.locator('#run-figures svg').count(), 1);
  assert.match(await page.textContent('#run-figures svg'), /steps/);
  await notBlank(page);
  await page.close();
});

test('report of a real swarmform grid run', async (t) => {
  if (!hasSubcommand(bin, 'grid')) {
    t.skip('swarmform grid is not in this build');
    return;
  }
  const run = join(work, 'grid-run');
  runCheck(bin, ['grid', 'triangle4', '--trials', '5', '--seed', '2', '--out', run]);
  const summary = JSON.parse(readFileSync(join(run, 'summary.json'), 'utf8'));
  const { page } = await loadReport([run], 'grid-run');
  for (const [outcome, count] of Object.entries(summary.outcomes))
    assert.equal(await page.textContent(`#outcomes tr[data-outcome="${outcome}"] td.num`), String(count));
  assert.equal(await page.locator('#trials tr').count(), summary.trials + 1);
  assert.ok(await page.locator('#run-figures svg').count() >= 1);
  await notBlank(page);
  await page.close();
});

test('report of a real swarmform sim run: times and trajectories figures inlined', async (t) => {
  if (!hasSubcommand(bin, 'sim')) {
    t.skip('swarmform sim is not in this build');
    return;
  }
  const run = join(work, 'sim-run');
  runCheck(bin, ['sim', 'triangle4', '--trials', '2', '--seed', '4', '--trace', '--out', run]);
  const summary = JSON.parse(readFileSync(join(run, 'summary.json'), 'utf8'));
  const { page } = await loadReport([run], 'sim-run');
  for (const [outcome, count] of Object.entries(summary.outcomes))
    assert.equal(await page.textContent(`#outcomes tr[data-outcome="${outcome}"] td.num`), String(count));
  assert.equal(await page.locator('#run-figures .figure[data-file="times.svg"] svg').count(), 1);
  assert.equal(await page.locator('#run-figures .figure[data-file="trajectories.svg"] svg').count(), 1);
  await notBlank(page);
  await page.close();
});

test('report --policy: the policy section, its exact moves and its most changed states drawn', async (t) => {
  if (!hasSubcommand(bin, 'optimise')) {
    t.skip('swarmform optimise is not in this build');
    return;
  }
  const policyFile = join(work, 'report-policy-t4.json');
  runSwarmform(bin, ['optimise', 'triangle4', '--max-iterations', '3', '--quiet', '--out', policyFile]);
  // What `swarmform global --policy` says, independently of the report.
  const global = JSON.parse(runSwarmform(bin, ['global', 'triangle4', '--policy', policyFile, '--format', 'json']));
  const { page } = await loadReport(['triangle4', '--skip', 'unique', '--policy', policyFile], 'report-policy');
  try {
    const sections = await page.evaluate(() => window.report.sections);
    assert.ok(sections.includes('policy'), `sections: ${sections}`);
    assert.equal(await page.isVisible('#policy'), true);
    const growth = await page.textContent('#policy-exact tr[data-policy="this policy"] td:nth-child(2)');
    assert.equal(growth, global.expected_steps.growth.mean.toFixed(2));
    const figures = page.locator('#policy .policy-state svg.state');
    assert.ok(await figures.count() >= 3, 'the most changed states are drawn');
    assert.equal(await figures.first().isVisible(), true);
    const data = await page.evaluate(() => window.report.data.policy);
    assert.equal(Number(await figures.first().getAttribute('data-state')), data.changed[0].state);
    await notBlank(page);
  } finally {
    await page.close();
  }
});
