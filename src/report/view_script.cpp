#include "report/view_script.hpp"

namespace swarmform::report {

namespace {

// Reads script#swarmform-data (see view_data) and animates it with an inline SVG.
constexpr const char* kViewScript = R"js(
(function () {
  'use strict';
  var D = JSON.parse(document.getElementById('swarmform-data').textContent);
  var N = D.robots, F = D.frameCount, grid = D.kind === 'grid';
  var COLORS = { d: '#2e9d4a', b: '#d4a017', a: '#d0432b', n: '#8a8a8a' };
  var NAMES = { d: 'desired', b: 'blocked', a: 'active', n: 'no neighbour' };
  var SVGNS = 'http://www.w3.org/2000/svg';
  var SPEEDS = [1, 2, 5, 10, 25, 50, 100, 250, 1000];

  function el(name, attrs, parent) {
    var e = document.createElementNS(SVGNS, name);
    for (var k in attrs) e.setAttribute(k, attrs[k]);
    if (parent) parent.appendChild(e);
    return e;
  }
  function niceStep(range, target) {
    if (range <= 0) return 1;
    var raw = range / target, mag = Math.pow(10, Math.floor(Math.log10(raw)));
    var steps = [1, 2, 5, 10];
    for (var i = 0; i < steps.length; i++) if (raw <= steps[i] * mag) return steps[i] * mag;
    return 10 * mag;
  }
  function fmt(v) { return Math.abs(v - Math.round(v)) < 1e-9 ? String(Math.round(v)) : String(parseFloat(v.toFixed(2))); }

  // Geometry: North up; grid cells are unit squares centred on integer coordinates. The
  // camera shows every frame at once, or (follow mode, for swarms that wander far) a window
  // the size of the swarm's largest extent that follows the swarm's bounding box.
  var b = D.bounds, pad = grid ? 1 : 0.8;
  var full = [b[0] - pad, b[1] - pad, b[2] + pad, b[3] + pad];
  var win = [D.extent[0] + 2 * pad + (grid ? 4 : 2), D.extent[1] + 2 * pad + (grid ? 4 : 2)];
  var followUseful = (full[2] - full[0]) > 1.5 * win[0] || (full[3] - full[1]) > 1.5 * win[1];
  var follow = followUseful;
  var x0, x1, y0, y1, scale, W, H;
  var left = 56, top = 12, right = 12, bottom = 46;
  function sx(x) { return left + (x - x0) * scale; }
  function sy(y) { return top + (y1 - y) * scale; }

  var svg = el('svg', { id: 'scene', 'font-family': 'sans-serif', 'font-size': 11 });
  var frame = el('rect', { fill: '#fbfbfb', stroke: '#999' }, svg);
  var gridLines = el('g', { stroke: '#e3e3e3' }, svg);
  var axes = el('g', { fill: '#444' }, svg);
  // Continuous traces: the sensing graph (pairs within rho_sensor) as thin lines.
  var rho = grid ? null : D.continuous.rhoSensor;
  var links = rho && N <= 200 ? el('g', { id: 'links', stroke: '#9bb3d6', 'stroke-width': 1.5 }, svg) : null;
  // A failed continuous trial: the link that broke, drawn in every frame.
  var failure = D.failure || null;
  var broken = failure && failure.link ? failure.link : null;
  var brokenLine = broken ? el('line', { id: 'broken-link', stroke: '#d62728', 'stroke-width': 3,
                                         'stroke-dasharray': '6 4', 'data-robots': broken.join('-') }, svg) : null;
  var brokenTitle = brokenLine ? el('title', {}, brokenLine) : null;
  var robotsG = el('g', { id: 'robots' }, svg);

  function drawBackground() {
    while (gridLines.firstChild) gridLines.removeChild(gridLines.firstChild);
    while (axes.firstChild) axes.removeChild(axes.firstChild);
    if (grid) {
      for (var gx = Math.ceil(x0 - 0.5) + 0.5; gx < x1; gx += 1)
        el('line', { x1: sx(gx), y1: sy(y0), x2: sx(gx), y2: sy(y1) }, gridLines);
      for (var gy = Math.ceil(y0 - 0.5) + 0.5; gy < y1; gy += 1)
        el('line', { x1: sx(x0), y1: sy(gy), x2: sx(x1), y2: sy(gy) }, gridLines);
    }
    // Axes with tick labels and titles.
    var stepX = grid ? Math.max(1, Math.round(niceStep(x1 - x0, 10))) : niceStep(x1 - x0, 8);
    var stepY = grid ? Math.max(1, Math.round(niceStep(y1 - y0, 10))) : niceStep(y1 - y0, 8);
    for (var tx = Math.ceil(x0 / stepX) * stepX; tx <= x1; tx += stepX) {
      el('line', { x1: sx(tx), y1: sy(y0), x2: sx(tx), y2: sy(y0) + 4, stroke: '#444' }, axes);
      el('text', { x: sx(tx), y: sy(y0) + 16, 'text-anchor': 'middle', class: 'xtick' }, axes).textContent = fmt(tx);
    }
    for (var ty = Math.ceil(y0 / stepY) * stepY; ty <= y1; ty += stepY) {
      el('line', { x1: sx(x0) - 4, y1: sy(ty), x2: sx(x0), y2: sy(ty), stroke: '#444' }, axes);
      el('text', { x: sx(x0) - 7, y: sy(ty) + 4, 'text-anchor': 'end', class: 'ytick' }, axes).textContent = fmt(ty);
    }
    el('text', { x: (sx(x0) + sx(x1)) / 2, y: H - 8, 'text-anchor': 'middle', id: 'x-axis-title' }, axes).textContent =
      grid ? 'x (cells, East)' : 'x (m, East)';
    el('text', { transform: 'translate(14,' + (sy(y0) + sy(y1)) / 2 + ') rotate(-90)', 'text-anchor': 'middle',
                 id: 'y-axis-title' }, axes).textContent = grid ? 'y (cells, North)' : 'y (m, North)';
  }
  // Sets the camera to [cx0, cy0, cx1, cy1]; a new size also resizes the picture.
  function setCamera(c) {
    var resized = x0 === undefined || Math.abs((c[2] - c[0]) - (x1 - x0)) > 1e-9 || Math.abs((c[3] - c[1]) - (y1 - y0)) > 1e-9;
    x0 = c[0]; y0 = c[1]; x1 = c[2]; y1 = c[3];
    if (resized) {
      scale = Math.max(4, Math.min(grid ? 48 : 90, 720 / Math.max(x1 - x0, y1 - y0)));
      W = left + (x1 - x0) * scale + right;
      H = top + (y1 - y0) * scale + bottom;
      svg.setAttribute('width', W);
      svg.setAttribute('height', H);
      svg.setAttribute('viewBox', '0 0 ' + W + ' ' + H);
      frame.setAttribute('x', left);
      frame.setAttribute('y', top);
      frame.setAttribute('width', (x1 - x0) * scale);
      frame.setAttribute('height', (y1 - y0) * scale);
      var radius = grid ? 0.38 * scale : Math.max(4, 0.18 * scale);
      for (var i = 0; i < circles.length; i++) circles[i].setAttribute('r', radius);
    }
    drawBackground();
  }
  // The follow camera: centred on the swarm's bounding box (whole cells for grid traces).
  function followCamera() {
    var mx = Infinity, Mx = -Infinity, my = Infinity, My = -Infinity;
    for (var i = 0; i < N; i++) {
      mx = Math.min(mx, pos[2 * i]); Mx = Math.max(Mx, pos[2 * i]);
      my = Math.min(my, pos[2 * i + 1]); My = Math.max(My, pos[2 * i + 1]);
    }
    var cx = (mx + Mx) / 2, cy = (my + My) / 2;
    if (grid) { cx = Math.round(cx); cy = Math.round(cy); }
    return [cx - win[0] / 2, cy - win[1] / 2, cx + win[0] / 2, cy + win[1] / 2];
  }

  var circles = [], titles = [];
  for (var i = 0; i < N; i++) {
    var c = el('circle', { 'data-robot': i, class: 'robot', stroke: '#222', 'stroke-width': 1 }, robotsG);
    titles.push(el('title', {}, c));
    circles.push(c);
  }
  document.getElementById('stage').appendChild(svg);

  // Positions of the current frame: grid traces replay the moves, continuous ones index the frames.
  var cur = 0, pos = new Array(2 * N);
  var moves = grid ? D.grid.moves : null;
  if (grid) for (var r = 0; r < N; r++) { pos[2 * r] = D.grid.start[r][0]; pos[2 * r + 1] = D.grid.start[r][1]; }

  function setFrame(i) {
    i = Math.max(0, Math.min(F - 1, Math.floor(Number(i) || 0)));
    if (grid) {
      while (cur < i) { var k = 5 * cur; pos[2 * moves[k]] = moves[k + 3]; pos[2 * moves[k] + 1] = moves[k + 4]; cur++; }
      while (cur > i) { cur--; var m = 5 * cur; pos[2 * moves[m]] = moves[m + 1]; pos[2 * moves[m] + 1] = moves[m + 2]; }
    } else {
      cur = i;
      var p = D.continuous.pos[i];
      for (var q = 0; q < 2 * N; q++) pos[q] = p[q];
    }
    render();
  }

  var scrub = document.getElementById('scrub'), label = document.getElementById('frame-label');
  var legend = document.getElementById('legend'), outcome = document.getElementById('outcome');
  scrub.max = String(F - 1);

  function render() {
    if (follow) {
      var cam = followCamera();
      if (cam[0] !== x0 || cam[1] !== y0 || cam[2] !== x1 || cam[3] !== y1) setCamera(cam);
    } else if (x0 !== full[0] || y0 !== full[1] || x1 !== full[2] || y1 !== full[3]) {
      setCamera(full);
    }
    if (links) {
      while (links.firstChild) links.removeChild(links.firstChild);
      for (var a = 0; a < N; a++)
        for (var c2 = a + 1; c2 < N; c2++) {
          var dx = pos[2 * a] - pos[2 * c2], dy = pos[2 * a + 1] - pos[2 * c2 + 1];
          if (dx * dx + dy * dy <= rho * rho)
            el('line', { x1: sx(pos[2 * a]), y1: sy(pos[2 * a + 1]), x2: sx(pos[2 * c2]), y2: sy(pos[2 * c2 + 1]) }, links);
        }
    }
    if (brokenLine) {
      var ba = broken[0], bb = broken[1];
      brokenLine.setAttribute('x1', sx(pos[2 * ba])); brokenLine.setAttribute('y1', sy(pos[2 * ba + 1]));
      brokenLine.setAttribute('x2', sx(pos[2 * bb])); brokenLine.setAttribute('y2', sy(pos[2 * bb + 1]));
      var len = Math.hypot(pos[2 * ba] - pos[2 * bb], pos[2 * ba + 1] - pos[2 * bb + 1]);
      brokenTitle.textContent = 'the link that broke: robots ' + ba + ' and ' + bb + ', ' + len.toFixed(3) + ' m apart';
      brokenLine.setAttribute('data-length', len.toFixed(3));
    }
    if (chartCursor) {
      var tc = D.continuous.t[cur];
      var inside = tc >= chartT0 && tc <= chartT1;
      chartCursor.setAttribute('visibility', inside ? 'visible' : 'hidden');
      if (inside) { chartCursor.setAttribute('x1', cx(tc)); chartCursor.setAttribute('x2', cx(tc)); }
    }
    var cls = D.classes[cur], acting = grid ? null : D.continuous.acting[cur];
    var counts = { d: 0, b: 0, a: 0, n: 0 };
    for (var i = 0; i < N; i++) {
      var x = pos[2 * i], y = pos[2 * i + 1], k = cls.charAt(i);
      counts[k]++;
      circles[i].setAttribute('cx', sx(x));
      circles[i].setAttribute('cy', sy(y));
      circles[i].setAttribute('fill', COLORS[k]);
      circles[i].setAttribute('data-class', NAMES[k]);
      var act = acting && acting.charAt(i) === '1';
      circles[i].setAttribute('stroke-width', act ? 3 : 1);
      circles[i].setAttribute('stroke', act ? '#1a4fd6' : '#222');
      titles[i].textContent = 'robot ' + i + ' at (' + fmt(x) + ', ' + fmt(y) + '): ' + NAMES[k] + (act ? ', acting' : '');
    }
    scrub.value = String(cur);
    label.textContent = grid ? 'step ' + cur + ' of ' + (F - 1)
                             : 't = ' + D.continuous.t[cur].toFixed(2) + ' s (frame ' + (cur + 1) + ' of ' + F + ')';
    var parts = [];
    ['d', 'b', 'a', 'n'].forEach(function (k) {
      if (k === 'n' && counts.n === 0) return;
      parts.push('<span data-class="' + NAMES[k] + '"><i style="background:' + COLORS[k] + '"></i>' + NAMES[k] + ': ' +
                 counts[k] + '</span>');
    });
    if (!grid) parts.push('<span><i style="background:#fff;border:3px solid #1a4fd6;box-sizing:border-box"></i>acting</span>');
    if (links) parts.push('<span><i style="background:#9bb3d6;border-radius:0;height:0.2em"></i>within sensing range (' + rho + ' m)</span>');
    legend.innerHTML = parts.join('');
    document.body.setAttribute('data-frame', String(cur));
    outcome.classList.toggle('shown', cur === F - 1);
    renderPolicy();
  }

  // view --policy: the probability of the move that led to this frame and its state's
  // policy row (grid), or the policy rows of the acting robots' states (continuous).
  var P = D.policy || null, policyBox = document.getElementById('policy-info'), policyNow = null;
  function policyTable(state, chosen) {
    var row = P.rows[String(state)];
    if (!row) return '<p>state ' + state + ' has no allowed action under these rules</p>';
    var h = '<table data-state="' + state + '"><tr><th>action</th><th>policy</th><th>uniform</th></tr>';
    row.forEach(function (r) {
      h += '<tr data-action="' + r[0] + '"' + (r[0] === chosen ? ' class="chosen"' : '') + '><td>' + r[1] + '</td><td>' +
           r[2].toFixed(3) + '</td><td>' + r[3].toFixed(3) + '</td></tr>';
    });
    return h + '</table>';
  }
  function renderPolicy() {
    if (!P || !policyBox) return;
    policyBox.hidden = false;
    var h = '<p class="muted">policy <code>' + String(P.source).replace(/[&<>"]/g, function (c) {
      return { '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' }[c];
    }) + '</code> (non-uniform in ' + P.nonUniform + ' states)</p>';
    if (grid) {
      var m = cur > 0 ? P.moves[cur - 1] : null;
      if (!m) {
        policyNow = null;
        h += '<p>no move yet: step forward to see each move\'s probability</p>';
      } else {
        var robot = D.grid.moves[5 * (cur - 1)];
        var row = P.rows[String(m[0])] || [];
        var label = '?';
        row.forEach(function (r) { if (r[0] === m[1]) label = r[1]; });
        policyNow = { robot: robot, state: m[0], action: m[1], label: label, probability: m[2],
                      row: row.map(function (r) { return { action: r[0], label: r[1], probability: r[2], uniform: r[3] }; }) };
        h += m[1] < 0 ? '<p id="policy-move">move ' + cur + ': robot ' + robot + ' in state ' + m[0] +
                            ' took an action its state does not allow under these rules</p>'
                      : '<p id="policy-move" data-probability="' + m[2] + '">move ' + cur + ': robot ' + robot +
                            ' in state ' + m[0] + ' moved <strong>' + label + '</strong> with probability <strong>' +
                            m[2].toFixed(3) + '</strong> (uniform ' + (row.length ? row[0][3].toFixed(3) : '?') + ')</p>' +
                            policyTable(m[0], m[1]);
      }
    } else {
      var acting = P.acting[cur] || [];
      policyNow = acting.map(function (a) { return { robot: a[0], state: a[1], row: P.rows[String(a[1])] || [] }; });
      h += acting.length ? '' : '<p>no robot acting in this frame</p>';
      acting.forEach(function (a) { h += '<p>robot ' + a[0] + ' acting in state ' + a[1] + '</p>' + policyTable(a[1], null); });
    }
    policyBox.innerHTML = h;
  }

  // The failure, in words, and the length of the broken link over time (with the sensing
  // range it crossed), a cursor at the current frame.
  var chartCursor = null, chartT0 = 0, chartT1 = 0, cx = null;
  if (failure) {
    var box = document.getElementById('failure');
    var words = 'failed: ' + failure.outcome + ' at t = ' + failure.time_s + ' s (frame ' + (failure.frame + 1) + ')';
    if (broken) words += '; the link between robots ' + broken[0] + ' and ' + broken[1] + ' broke (red dashes)';
    if (failure.acting_at_break) words += '; acting at that moment: ' + (failure.acting_at_break.join(', ') || 'nobody');
    if (failure.acted_in_window) words += '; acted shortly before: ' + (failure.acted_in_window.join(', ') || 'nobody');
    var para = document.createElement('p');
    para.id = 'failure-text';
    para.textContent = words;
    box.appendChild(para);
    var hist = failure.length_history;
    if (hist && hist.length > 1) {
      var cw = 520, ch = 170, cl = 48, cr = 12, ct = 12, cb = 34;
      chartT0 = hist[0][0]; chartT1 = hist[hist.length - 1][0];
      var lmax = rho || 0;
      hist.forEach(function (h) { lmax = Math.max(lmax, h[1]); });
      lmax *= 1.08;
      cx = function (t) { return cl + (t - chartT0) / Math.max(1e-9, chartT1 - chartT0) * (cw - cl - cr); };
      var cy = function (l) { return ct + (1 - l / lmax) * (ch - ct - cb); };
      var chart = el('svg', { id: 'link-chart', width: cw, height: ch, viewBox: '0 0 ' + cw + ' ' + ch,
                              'font-family': 'sans-serif', 'font-size': 11 });
      el('rect', { x: cl, y: ct, width: cw - cl - cr, height: ch - ct - cb, fill: '#fbfbfb', stroke: '#999' }, chart);
      var pts = hist.map(function (h) { return cx(h[0]).toFixed(1) + ',' + cy(h[1]).toFixed(1); }).join(' ');
      el('polyline', { points: pts, fill: 'none', stroke: '#d62728', 'stroke-width': 1.8, id: 'link-length' }, chart);
      if (rho) {
        el('line', { x1: cl, x2: cw - cr, y1: cy(rho), y2: cy(rho), stroke: '#1a4fd6', 'stroke-dasharray': '5 3' }, chart);
        el('text', { x: cl + 4, y: cy(rho) - 4, fill: '#1a4fd6' }, chart).textContent = 'sensing range ' + rho + ' m';
      }
      var ls = niceStep(lmax, 4);
      for (var lv = 0; lv <= lmax; lv += ls) {
        el('line', { x1: cl - 4, x2: cl, y1: cy(lv), y2: cy(lv), stroke: '#444' }, chart);
        el('text', { x: cl - 7, y: cy(lv) + 4, 'text-anchor': 'end' }, chart).textContent = fmt(lv);
      }
      var ts2 = niceStep(chartT1 - chartT0, 6);
      for (var tv = Math.ceil(chartT0 / ts2) * ts2; tv <= chartT1 + 1e-9; tv += ts2) {
        el('line', { x1: cx(tv), x2: cx(tv), y1: ch - cb, y2: ch - cb + 4, stroke: '#444' }, chart);
        el('text', { x: cx(tv), y: ch - cb + 16, 'text-anchor': 'middle' }, chart).textContent = fmt(tv);
      }
      el('text', { x: (cl + cw - cr) / 2, y: ch - 4, 'text-anchor': 'middle' }, chart).textContent =
        't (s): length of the link ' + broken[0] + '-' + broken[1] + ' (m)';
      chartCursor = el('line', { y1: ct, y2: ch - cb, stroke: '#333', id: 'link-chart-cursor' }, chart);
      box.appendChild(chart);
    }
    var toFailure = document.getElementById('to-failure');
    toFailure.hidden = false;
    toFailure.addEventListener('click', function () { pause(); setFrame(failure.frame); });
  }

  var endText = 'end: ' + (D.outcome || '?');
  if (grid) endText += ' after ' + (D.end && D.end.steps !== undefined ? D.end.steps : F - 1) + ' steps';
  else if (D.end && D.end.time_s !== undefined) {
    endText += ' at t = ' + D.end.time_s + ' s';
    if (D.end.formed_time_s !== undefined && D.end.formed_time_s !== null)
      endText += ' (the pattern first held at t = ' + D.end.formed_time_s + ' s)';
  }
  outcome.textContent = endText;

  // Playback: `speed` frames per second of wall time.
  var followBox = document.getElementById('follow');
  followBox.checked = follow;
  followBox.disabled = !followUseful;
  followBox.addEventListener('change', function () { follow = followBox.checked; render(); });
  var speed = document.getElementById('speed'), playBtn = document.getElementById('play');
  SPEEDS.forEach(function (s) {
    var o = document.createElement('option');
    o.value = String(s);
    o.textContent = s + (grid ? ' steps/s' : ' frames/s');
    speed.appendChild(o);
  });
  speed.value = String(grid ? (F > 2000 ? 250 : F > 300 ? 50 : 10) : 10);
  var playing = false, last = 0, acc = 0;
  function tick(ts) {
    if (!playing) return;
    acc += (ts - last) * Number(speed.value) / 1000;
    last = ts;
    var n = Math.floor(acc);
    if (n > 0) { acc -= n; setFrame(Math.min(F - 1, cur + n)); }
    if (cur >= F - 1) { pause(); return; }
    requestAnimationFrame(tick);
  }
  function play() {
    if (playing) return;
    if (cur >= F - 1) setFrame(0);
    playing = true; acc = 0; last = performance.now();
    playBtn.textContent = 'Pause';
    document.body.setAttribute('data-playing', '1');
    requestAnimationFrame(tick);
  }
  function pause() {
    playing = false;
    playBtn.textContent = 'Play';
    document.body.setAttribute('data-playing', '0');
  }
  playBtn.addEventListener('click', function () { playing ? pause() : play(); });
  document.getElementById('step-back').addEventListener('click', function () { pause(); setFrame(cur - 1); });
  document.getElementById('step-forward').addEventListener('click', function () { pause(); setFrame(cur + 1); });
  scrub.addEventListener('input', function () { pause(); setFrame(scrub.value); });
  document.addEventListener('keydown', function (e) {
    if (e.target && e.target.tagName === 'SELECT') return;
    if (e.key === ' ') { e.preventDefault(); playing ? pause() : play(); }
    else if (e.key === 'ArrowRight') { pause(); setFrame(cur + 1); }
    else if (e.key === 'ArrowLeft') { pause(); setFrame(cur - 1); }
  });

  window.viewer = {
    kind: D.kind,
    frameCount: F,
    robots: N,
    outcome: D.outcome,
    frame: function () { return cur; },
    goTo: function (i) { setFrame(i); return cur; },
    currentPositions: function () {
      var out = [];
      for (var i = 0; i < N; i++) out.push([pos[2 * i], pos[2 * i + 1]]);
      return out;
    },
    currentClasses: function () { return D.classes[cur].split('').map(function (k) { return NAMES[k]; }); },
    play: play,
    pause: pause,
    isPlaying: function () { return playing; },
    following: function () { return follow; },
    failureFrame: function () { return failure ? failure.frame : null; },
    brokenLink: function () { return broken ? broken.slice() : null; },
    policyInfo: function () { return policyNow; }
  };
  document.body.setAttribute('data-kind', D.kind);
  document.body.setAttribute('data-frame-count', String(F));
  document.body.setAttribute('data-outcome', D.outcome || '');
  // A failed trial opens at the moment it failed.
  if (failure) document.body.setAttribute('data-failure-frame', String(failure.frame));
  setFrame(failure ? failure.frame : 0);
  document.body.setAttribute('data-ready', '1');
})();
)js";

}  // namespace

const std::string& view_script() {
  static const std::string script = kViewScript;
  return script;
}

}  // namespace swarmform::report
