// Internal to metrics/report.cpp: the report's inline style sheet and script (no network:
// the single form holds everything; the folder form reads its PNGs and its ray viewer's
// side files, rays/band-NNNN.js, from beside the page).

namespace dvrdiff::metrics {

inline constexpr const char* kReportCss = R"CSS(
body{font-family:system-ui,sans-serif;margin:1.5em;color:#222;max-width:1400px}
h1{font-size:1.5em}h2{font-size:1.25em;border-bottom:1px solid #ccc;margin-top:1.6em}h3{font-size:1.05em}
table{border-collapse:collapse;margin:.6em 0}td,th{border:1px solid #ccc;padding:2px 7px;text-align:right}
td:first-child,th:first-child{text-align:left}caption{text-align:left;font-size:.9em;padding:3px 0;color:#444}
table.specs td{text-align:left;font-size:.85em}table.specs tr.differs td{background:#ffe9a8}
table.specs.only-diff tr:not(.differs):not(:first-child){display:none}
.scroll{max-height:420px;overflow:auto;border:1px solid #eee}
.note{color:#555;font-size:.88em}.meta{color:#666;font-size:.9em}
.fail{background:#fdd;border:1px solid #c66;padding:.4em 1em}.warn{background:#fff3cd;padding:.4em}
.pairing{background:#eef5ff;padding:.4em;border-left:4px solid #58f}
figure{display:inline-block;margin:6px 10px 6px 0;vertical-align:top}figcaption{font-size:.85em;color:#333}
.pickwrap{position:relative;display:inline-block}
img.pick{width:320px;image-rendering:pixelated;cursor:crosshair;border:1px solid #888}
.marker{position:absolute;display:none;width:8px;height:8px;border:2px solid #f0f;pointer-events:none}
img.map{max-width:420px;image-rendering:pixelated}img.map.viridis{display:none}
body.viridis img.map.viridis{display:inline}body.viridis img.map.rainbow{display:none}
.viewer{border:1px solid #ccc;padding:.5em;margin:.5em 0;min-height:2em;background:#fafafa}
svg.plot{display:block;margin:4px 0}pre.table{font-size:.8em;background:#f6f6f6;padding:.6em;overflow:auto}
)CSS";

inline constexpr const char* kReportJs = R"JS(
(function () {
  'use strict';
  var errors = [];
  window.addEventListener('error', function (e) { errors.push(String(e.message)); });
  var D = null;
  try { D = JSON.parse(document.getElementById('raydata').textContent); } catch (e) { errors.push('ray data: ' + e); }
  var SVGNS = 'http://www.w3.org/2000/svg';
  function el(name, attrs, parent) {
    var e = document.createElementNS(SVGNS, name);
    for (var k in attrs) e.setAttribute(k, attrs[k]);
    if (parent) parent.appendChild(e);
    return e;
  }
  function fmt(v) {
    if (v === null || v === undefined || !isFinite(v)) return 'undef';
    var a = Math.abs(v);
    if (a !== 0 && (a >= 1e5 || a < 1e-3)) return v.toExponential(2);
    return (+v.toPrecision(4)).toString();
  }
  document.querySelectorAll('input[name=cmap]').forEach(function (r) {
    r.addEventListener('change', function () {
      if (r.checked) document.body.classList.toggle('viridis', r.value === 'viridis');
    });
  });
  var od = document.getElementById('only-diff');
  if (od) od.addEventListener('change', function () {
    document.getElementById('spec-table').classList.toggle('only-diff', od.checked);
  });

  // ---- The records of a pixel, from the inline data or a side file ----
  // An entry is a record or a group of consecutive records: with n records in m entries,
  // entry g holds records [floor(g n / m), floor((g + 1) n / m)) (ray_entries in C++).
  function entriesOf(f, start, m, total) {
    var out = [];
    for (var g = 0; g < m; g++) {
      var i = (start + g) * 7;
      out.push({t0: f[i], t1: f[i + 1], r: f[i + 2], g: f[i + 3], b: f[i + 4], a: f[i + 5], acc: f[i + 6],
                n: Math.floor((g + 1) * total / m) - Math.floor(g * total / m)});
    }
    return out;
  }
  function shown(total) { return D.groups && total > D.groups ? D.groups : total; }
  function metricsOf(f, start) {
    return D.alphas.map(function (al, ai) {
      var v = [];
      for (var j = 0; j < 9; j++) { var x = f[start + ai * 9 + j]; v.push(isNaN(x) ? null : x); }
      return v;
    });
  }
  function bytes(b64) {
    var s = atob(b64), u = new Uint8Array(s.length);
    for (var i = 0; i < s.length; i++) u[i] = s.charCodeAt(i);
    return u.buffer;
  }
  function float32(b64) { var b = bytes(b64); return new Float32Array(b, 0, b.byteLength >> 2); }
  function uint16(b64) { var b = bytes(b64); return new Uint16Array(b, 0, b.byteLength >> 1); }
  function half(h) {
    var s = h & 0x8000 ? -1 : 1, e = (h >> 10) & 31, m = h & 1023;
    if (e === 0) return s * m * 5.960464477539063e-8;
    if (e === 31) return m ? NaN : s * Infinity;
    return s * (1 + m / 1024) * Math.pow(2, e - 15);
  }
  // A side file's input as 7 numbers per entry (t0, t1, r, g, b, alpha, acc), as inline.
  function unpack(inp, npix) {
    var range = float32(inp.range), t = uint16(inp.t), c = uint16(inp.rgba), acc = float32(inp.acc);
    var f = new Float64Array(acc.length * 7), e = 0, q = 0;
    for (var i = 0; i < npix; i++) {
      var m = shown(inp.count[i]);
      if (!m) continue;
      var t0 = range[2 * q], step = (range[2 * q + 1] - t0) / 65535;
      q++;
      for (var g = 0; g < m; g++, e++) {
        f[7 * e] = t0 + t[2 * e] * step;
        f[7 * e + 1] = t0 + t[2 * e + 1] * step;
        for (var j = 0; j < 4; j++) f[7 * e + 2 + j] = half(c[4 * e + j]);
        f[7 * e + 6] = acc[e];
      }
    }
    return f;
  }
  var bands = {}, waiting = {};
  window.dvrdiffRays = function (b, band) {
    var npix = band.rows * D.w, ins = {};
    for (var label in band.inputs) {
      var c = band.inputs[label].count, off = [0];
      for (var i = 0; i < npix; i++) off.push(off[i] + shown(c[i]));
      ins[label] = {count: c, off: off, f: unpack(band.inputs[label], npix)};
    }
    var prs = band.pairs.map(function (pb, k) {
      if (!pb) return null;
      var pr = D.pairs[k], a = ins[pr.test], r = ins[pr.ref], at = {}, n = 0;
      for (var i = 0; i < npix; i++) if ((a && a.count[i]) || (r && r.count[i])) at[i] = n++;
      return {at: at, f: float32(pb.f)};
    });
    bands[b] = {y0: band.y0, inputs: ins, pairs: prs};
    var w = waiting[b] || [];
    delete waiting[b];
    w.forEach(function (cb) { cb(); });
  };
  function withBand(b, cb) {
    if (bands[b]) { cb(); return; }
    if (!waiting[b]) {
      waiting[b] = [];
      var s = document.createElement('script');
      s.src = 'rays/band-' + ('000' + b).slice(-4) + '.js';
      s.onerror = function () {
        var w = waiting[b] || [];
        delete waiting[b];
        w.forEach(function (f) { f(s.src); });
      };
      document.head.appendChild(s);
    }
    waiting[b].push(cb);
  }
  // Calls cb({px, py, sides: {label: {entries, total}}, m}) or cb(null, problem).
  function pixelData(k, x, y, cb) {
    var pr = D.pairs[k], labels = [pr.test, pr.ref];
    if (D.form === 'single') {
      var s = D.cell, px = Math.min(D.w - 1, Math.floor(x / s) * s + Math.floor(s / 2));
      var py = Math.min(D.h - 1, Math.floor(y / s) * s + Math.floor(s / 2)), p = py * D.w + px, sides = {};
      labels.forEach(function (l) {
        var a = (D.inputs[l] || {})[p] || [], m = a.length / 7, t = (D.totals[l] || {})[p] || m;
        sides[l] = {entries: entriesOf(a, 0, m, t), total: t};
      });
      cb({px: px, py: py, sides: sides, m: pr.px[p] || null});
      return;
    }
    var b = Math.floor(y / D.band_rows);
    withBand(b, function (problem) {
      if (problem) { cb(null, 'cannot load ' + problem + ' (keep the rays folder beside report.html)'); return; }
      var band = bands[b], i = (y - band.y0) * D.w + x, sides = {};
      labels.forEach(function (l) {
        var inp = band.inputs[l];
        if (!inp) { sides[l] = {entries: [], total: 0}; return; }
        sides[l] = {entries: entriesOf(inp.f, inp.off[i], inp.off[i + 1] - inp.off[i], inp.count[i]),
                    total: inp.count[i]};
      });
      var bp = band.pairs[k], m = bp && bp.at[i] !== undefined ? metricsOf(bp.f, bp.at[i] * 9 * D.alphas.length) : null;
      cb({px: x, py: y, sides: sides, m: m});
    });
  }

  // ---- Plots ----
  var PW = 600, L = 50, R = 12, T = 20, B = 28;
  function axis(svg, X, x0, x1, H) {
    for (var k = 0; k <= 4; k++) {
      var t = x0 + (x1 - x0) * k / 4, x = X(t);
      el('line', {x1: x, x2: x, y1: H - B, y2: H - B + 3, stroke: '#999'}, svg);
      el('text', {x: x, y: H - B + 14, 'text-anchor': k === 4 ? 'end' : 'middle', 'font-size': 10}, svg).textContent = fmt(t);
    }
    el('text', {x: PW - R, y: H - 2, 'text-anchor': 'end', 'font-size': 10}, svg).textContent = 'depth t';
  }
  function scaleX(x0, x1) { return function (t) { return L + (t - x0) / ((x1 - x0) || 1) * (PW - L - R); }; }
  // Each entry as its own bar in a lane, front (top) to back: x = [t0, t1], filled with its
  // colour (un-associated), fill opacity 0.15 + 0.85 alpha.
  function lanes(parent, label, side, x0, x1) {
    var E = side.entries, n = E.length, lane = Math.max(4, Math.min(14, Math.floor(260 / n)));
    var H = T + B + n * lane, X = scaleX(x0, x1);
    var svg = el('svg', {width: PW, height: H, 'class': 'plot lanes'}, parent);
    el('text', {x: L, y: 13, 'font-size': 12, 'font-weight': 'bold'}, svg).textContent = label + ': ' +
      (n < side.total ? side.total + ' records in ' + n + ' groups' : n + ' records') + ', front (top) to back';
    el('rect', {x: L, y: T, width: PW - L - R, height: n * lane, fill: '#fff', stroke: '#999'}, svg);
    el('text', {x: L - 5, y: T + Math.min(lane, 10), 'text-anchor': 'end', 'font-size': 10}, svg).textContent = '1';
    if (n > 1) el('text', {x: L - 5, y: T + n * lane, 'text-anchor': 'end', 'font-size': 10}, svg).textContent = n;
    E.forEach(function (e, i) {
      var c = [e.r, e.g, e.b].map(function (v) {
        var u = e.a > 1e-6 ? v / e.a : v;
        return Math.round(255 * Math.max(0, Math.min(1, u)));
      });
      var xa = X(e.t0), xb = X(e.t1);
      if (xb - xa < 1.5) { xa -= 0.75; xb = xa + 1.5; }
      var r = el('rect', {x: xa.toFixed(1), y: T + i * lane + 0.5, width: (xb - xa).toFixed(1), height: lane - 1,
                          fill: 'rgb(' + c.join(',') + ')', 'fill-opacity': (0.15 + 0.85 * e.a).toFixed(3),
                          stroke: '#666', 'stroke-width': 0.4, 'class': 'entry'}, svg);
      el('title', {}, r).textContent = (e.n > 1 ? e.n + ' records' : 'record') + ' ' + (i + 1) + ': t = [' + fmt(e.t0) +
        ', ' + fmt(e.t1) + '], colour (' + fmt(e.r) + ', ' + fmt(e.g) + ', ' + fmt(e.b) + ') associated, \u03b1 ' +
        fmt(e.a) + ', accumulated ' + fmt(e.acc);
    });
    axis(svg, X, x0, x1, H);
    return svg;
  }
  var DASHES = ['none', '6 3', '2 2', '8 3 2 3', '1 4'];
  // Accumulated opacity against depth (after each entry, at the end of its interval), the
  // alphas as grey lines, and where each side reached each alpha (its NS) as vertical lines;
  // every line is named in the legend beside the plot, not on the plot.
  function accPlot(parent, pr, sides, m, x0, x1) {
    var legend = [];
    legend.push({color: '#333', dash: 'none', text: pr.test + ': accumulated opacity'});
    legend.push({color: '#ff7f0e', dash: '5 3', text: pr.ref + ': accumulated opacity'});
    legend.push({color: '#999', dash: '4 3', text: '\u03b1 = ' + D.alphas.join(', ')});
    var vl = [];
    if (m) D.alphas.forEach(function (al, i) {
      var v = m[i], dash = DASHES[i % DASHES.length];
      [[pr.test, v[0], v[2], '#333'], [pr.ref, v[1], v[3], '#ff7f0e']].forEach(function (q) {
        var text = 'NS ' + q[0] + ' at \u03b1 ' + al + ': ' + (q[2] === null ? 'not reached' : fmt(q[1]) + ', t = ' + fmt(q[2]));
        legend.push({color: q[3], dash: dash, text: text, vertical: true});
        if (q[2] !== null) vl.push({t: q[2], color: q[3], dash: dash});
      });
    });
    var LW = 300, H = Math.max(180, T + 14 * legend.length + 10 + B), X = scaleX(x0, x1);
    function Y(v) { return T + (1 - v) * (H - T - B); }
    var svg = el('svg', {width: PW + LW, height: H, 'class': 'plot acc'}, parent);
    el('text', {x: L, y: 13, 'font-size': 12, 'font-weight': 'bold'}, svg).textContent = 'accumulated opacity';
    el('rect', {x: L, y: T, width: PW - L - R, height: H - T - B, fill: '#fff', stroke: '#999'}, svg);
    for (var k = 0; k <= 4; k++) {
      var y = Y(k / 4);
      el('line', {x1: L - 3, x2: L, y1: y, y2: y, stroke: '#999'}, svg);
      el('text', {x: L - 5, y: y + 4, 'text-anchor': 'end', 'font-size': 10}, svg).textContent = fmt(k / 4);
    }
    axis(svg, X, x0, x1, H);
    D.alphas.forEach(function (al) {
      el('line', {x1: L, x2: PW - R, y1: Y(al), y2: Y(al), stroke: '#999', 'stroke-dasharray': '4 3', 'class': 'alpha-line'}, svg);
    });
    vl.forEach(function (h) {
      el('line', {x1: X(h.t), x2: X(h.t), y1: T, y2: H - B, stroke: h.color, 'stroke-dasharray': h.dash,
                  'class': 'ns-line'}, svg);
    });
    [[sides[pr.test], '#333', 'none'], [sides[pr.ref], '#ff7f0e', '5 3']].forEach(function (q) {
      var E = q[0].entries;
      if (!E.length) return;
      var d = 'M' + X(E[0].t0).toFixed(1) + ' ' + Y(0).toFixed(1), t = E[0].t0;
      E.forEach(function (e) { t = Math.max(t, e.t1); d += 'L' + X(t).toFixed(1) + ' ' + Y(e.acc).toFixed(1); });
      el('path', {d: d, fill: 'none', stroke: q[1], 'stroke-width': 2, 'stroke-dasharray': q[2], 'class': 'series'}, svg);
    });
    var lx = PW + 4;
    legend.forEach(function (g, i) {
      var y = T + 14 * i + 6;
      if (g.vertical) el('line', {x1: lx + 9, x2: lx + 9, y1: y - 6, y2: y + 6, stroke: g.color, 'stroke-width': 1.5,
                                  'stroke-dasharray': g.dash}, svg);
      else el('line', {x1: lx, x2: lx + 18, y1: y, y2: y, stroke: g.color, 'stroke-width': 2, 'stroke-dasharray': g.dash}, svg);
      el('text', {x: lx + 24, y: y + 4, 'font-size': 10, 'class': 'legend'}, svg).textContent = g.text;
    });
    return svg;
  }

  // ---- The viewer ----
  function recordText(label, side) {
    var n = side.entries.length;
    if (n < side.total) return label + ' has ' + side.total + ' records, shown in ' + n + ' groups of consecutive records';
    return label + ' has ' + side.total + ' records';
  }
  var finished = {};  // selftest: called once viewer k has drawn
  function show(k, x, y) {
    var viewer = document.getElementById('viewer-' + k);
    if (!viewer) return;
    var want = x + ',' + y;
    viewer.setAttribute('data-want', want);
    function done() { var f = finished[k]; delete finished[k]; if (f) f(); }
    if (!D) { viewer.textContent = 'This report holds no sample records.'; done(); return; }
    pixelData(k, x, y, function (P, problem) {
      if (viewer.getAttribute('data-want') !== want) return;  // a later click won
      viewer.innerHTML = '';
      if (!P) { viewer.textContent = problem; errors.push(problem); done(); return; }
      draw(viewer, k, x, y, P);
      viewer.setAttribute('data-pixel', P.px + ',' + P.py);
      done();
    });
  }
  function draw(viewer, k, x, y, P) {
    var pr = D.pairs[k], A = P.sides[pr.test], Bs = P.sides[pr.ref], m = P.m, s = D.cell;
    var head = document.createElement('p');
    head.className = 'ray-head';
    head.textContent = 'Pixel (' + P.px + ', ' + P.py + ')' +
      (s > 1 ? ', the centre of the ' + s + '\u00d7' + s + ' cell holding (' + x + ', ' + y + ')' : '') + ': ' +
      recordText(pr.test, A) + '; ' + recordText(pr.ref, Bs) + '; Corr pairing: ' + pr.pairing + '.';
    viewer.appendChild(head);
    if (m) {
      var tbl = document.createElement('table');
      tbl.className = 'metrics ray-table';
      var html = '<tr><th>\u03b1</th><th>NS ' + pr.test + '</th><th>NS ' + pr.ref + '</th><th>NSD</th><th>depth ' +
        pr.test + '</th><th>depth ' + pr.ref + '</th><th>Corr R</th><th>Corr G</th><th>Corr B</th><th>Corr A</th><th>Corr grey</th></tr>';
      D.alphas.forEach(function (al, i) {
        var v = m[i], nsd = (v[0] !== null && v[1] !== null) ? v[0] - v[1] : null;
        html += '<tr><td>' + al + '</td><td>' + fmt(v[0]) + '</td><td>' + fmt(v[1]) + '</td><td>' + fmt(nsd) +
          '</td><td>' + fmt(v[2]) + '</td><td>' + fmt(v[3]) + '</td>' +
          [4, 5, 6, 7, 8].map(function (j) { return '<td>' + fmt(v[j]) + '</td>'; }).join('') + '</tr>';
      });
      tbl.innerHTML = html;
      viewer.appendChild(tbl);
    }
    if (!A.entries.length && !Bs.entries.length) {
      var n = document.createElement('p');
      n.textContent = 'No records at this pixel in either rendering (nothing along the ray contributed).';
      viewer.appendChild(n);
      return;
    }
    var all = A.entries.concat(Bs.entries);
    var x0 = Math.min.apply(null, all.map(function (r) { return r.t0; }));
    var x1 = Math.max.apply(null, all.map(function (r) { return r.t1; }));
    if (!(x1 > x0)) x1 = x0 + 1;
    var note = document.createElement('p');
    note.className = 'note';
    note.textContent = 'Each record (or group of consecutive records, composited among themselves) is a bar over ' +
      'its depth interval [t0, t1], one lane each, in the order composited, filled with its colour (un-associated) ' +
      'at fill opacity 0.15 + 0.85 \u03b1; hover a bar for its numbers.';
    viewer.appendChild(note);
    [[pr.test, A], [pr.ref, Bs]].forEach(function (q) { if (q[1].entries.length) lanes(viewer, q[0], q[1], x0, x1); });
    accPlot(viewer, pr, P.sides, m, x0, x1);
    viewer.setAttribute('data-entries', all.length);
  }
  document.querySelectorAll('img.pick').forEach(function (img) {
    img.addEventListener('click', function (e) {
      // The image's content box: inside its border.
      var rect = img.getBoundingClientRect(), w = img.naturalWidth, h = img.naturalHeight;
      var x = Math.max(0, Math.min(w - 1, Math.floor((e.clientX - rect.left - img.clientLeft) / img.clientWidth * w)));
      var y = Math.max(0, Math.min(h - 1, Math.floor((e.clientY - rect.top - img.clientTop) / img.clientHeight * h)));
      img.closest('section').querySelectorAll('.pickwrap').forEach(function (wrap) {
        var mk = wrap.querySelector('.marker'), im = wrap.querySelector('img');
        mk.style.display = 'block';
        mk.style.left = ((x + 0.5) / w * im.clientWidth - 6) + 'px';
        mk.style.top = ((y + 0.5) / h * im.clientHeight - 6) + 'px';
      });
      show(+img.getAttribute('data-pair'), x, y);
    });
  });
  // With #selftest in the address: check every image decoded, click a pixel in every pair's
  // rendering (its probe pixel, or the one named by #selftest=X,Y) and check that the viewer
  // shows that pixel with its plots; the verdict goes into <html data-selftest="ok: ...">
  // and a <pre id="selftest"> (for headless browsers).
  function selftest() {
    var problems = [], clicked = 0;
    document.querySelectorAll('img').forEach(function (img) {
      if (!img.complete || !img.naturalWidth) problems.push('broken image: ' + img.alt);
    });
    var named = /selftest=(\d+),(\d+)/.exec(location.hash);
    var sections = Array.prototype.slice.call(document.querySelectorAll('section.pair'));
    function next(i) {
      if (i === sections.length) { verdict(); return; }
      var img = sections[i].querySelector('img.pick');
      if (!img || !D) { next(i + 1); return; }
      var k = +img.getAttribute('data-pair'), pr = D.pairs[k];
      var target = named ? +named[2] * D.w + +named[1] : pr.probe;
      if (target < 0) { next(i + 1); return; }
      var x = target % D.w, y = Math.floor(target / D.w), rect = img.getBoundingClientRect();
      finished[k] = function () {
        var v = document.getElementById('viewer-' + k);
        var lanesN = v.querySelectorAll('svg.plot.lanes').length, accN = v.querySelectorAll('svg.plot.acc').length;
        var curves = v.querySelectorAll('path.series').length, bars = v.querySelectorAll('rect.entry').length;
        var alphaLines = v.querySelectorAll('line.alpha-line').length, entries = +(v.getAttribute('data-entries') || 0);
        var empty = !entries && !lanesN && !accN && !named ? 'no records' : '';
        if (v.getAttribute('data-pixel') !== x + ',' + y || empty || (entries &&
            (accN !== 1 || lanesN < 1 || curves === 0 || bars !== entries || alphaLines !== D.alphas.length)))
          problems.push('pair ' + k + ': a click at pixel (' + x + ', ' + y + ') gave ' + lanesN + ' lane plots, ' +
                        accN + ' opacity plots, ' + curves + ' curves, ' + bars + ' of ' + entries + ' bars, ' +
                        alphaLines + ' alpha lines, pixel ' + v.getAttribute('data-pixel'));
        else clicked++;
        next(i + 1);
      };
      // Event coordinates are whole CSS pixels: the one nearest the pixel's centre.
      img.dispatchEvent(new MouseEvent('click', {bubbles: true,
        clientX: Math.round(rect.left + img.clientLeft + (x + 0.5) / D.w * img.clientWidth),
        clientY: Math.round(rect.top + img.clientTop + (y + 0.5) / D.h * img.clientHeight)}));
    }
    function verdict() {
      problems = errors.concat(problems);
      var result = problems.length ? 'fail: ' + problems.join('; ') : 'ok: ' + clicked + ' ray viewers';
      document.documentElement.setAttribute('data-selftest', result);
      var pre = document.createElement('pre');
      pre.id = 'selftest';
      pre.textContent = 'selftest ' + result;
      document.body.appendChild(pre);
    }
    next(0);
  }
  window.addEventListener('load', function () { if (location.hash.indexOf('selftest') >= 0) selftest(); });
})();
)JS";

}  // namespace dvrdiff::metrics
