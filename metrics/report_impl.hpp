// Internal to metrics/report.cpp: the report's inline style sheet and script (no network:
// everything is in the HTML file).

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
  function recordsOf(label, p) {
    if (!D || !D.inputs[label]) return [];
    var a = D.inputs[label][p];
    if (!a) return [];
    var out = [];
    for (var i = 0; i + 6 < a.length; i += 7)
      out.push({t0: a[i], t1: a[i + 1], r: a[i + 2], g: a[i + 3], b: a[i + 4], a: a[i + 5], acc: a[i + 6]});
    return out;
  }
  function plot(parent, title, series, x0, x1, ymin, ymax, hlines, vlines) {
    var W = 600, H = 180, L = 50, R = 12, T = 18, B = 28;
    var svg = el('svg', {width: W, height: H, 'class': 'plot'}, parent);
    function X(t) { return L + (t - x0) / ((x1 - x0) || 1) * (W - L - R); }
    function Y(v) { return T + (1 - (v - ymin) / ((ymax - ymin) || 1)) * (H - T - B); }
    el('rect', {x: L, y: T, width: W - L - R, height: H - T - B, fill: '#fff', stroke: '#999'}, svg);
    el('text', {x: L, y: 12, 'font-size': 12, 'font-weight': 'bold'}, svg).textContent = title;
    for (var k = 0; k <= 4; k++) {
      var v = ymin + (ymax - ymin) * k / 4, y = Y(v);
      el('line', {x1: L - 3, x2: L, y1: y, y2: y, stroke: '#999'}, svg);
      el('text', {x: L - 5, y: y + 4, 'text-anchor': 'end', 'font-size': 10}, svg).textContent = fmt(v);
      var t = x0 + (x1 - x0) * k / 4, x = X(t);
      el('line', {x1: x, x2: x, y1: H - B, y2: H - B + 3, stroke: '#999'}, svg);
      el('text', {x: x, y: H - B + 14, 'text-anchor': 'middle', 'font-size': 10}, svg).textContent = fmt(t);
    }
    el('text', {x: W - R, y: H - 2, 'text-anchor': 'end', 'font-size': 10}, svg).textContent = 'depth t';
    (hlines || []).forEach(function (h) {
      var y = Y(h.v);
      el('line', {x1: L, x2: W - R, y1: y, y2: y, stroke: h.color, 'stroke-dasharray': '4 3', 'class': 'alpha-line'}, svg);
      el('text', {x: W - R - 2, y: y - 2, 'text-anchor': 'end', 'font-size': 10, fill: h.color}, svg).textContent = h.label;
    });
    (vlines || []).forEach(function (h) {
      var x = X(h.t);
      el('line', {x1: x, x2: x, y1: T, y2: H - B, stroke: h.color, 'stroke-dasharray': h.dash || '2 2', 'class': 'ns-line'}, svg);
      var right = x > L + 0.6 * (W - L - R);
      el('text', {x: right ? x - 3 : x + 3, y: T + 10 + (h.row || 0) * 11, 'font-size': 10, fill: h.color,
                  'text-anchor': right ? 'end' : 'start'}, svg).textContent = h.label;
    });
    series.forEach(function (s) {
      var d = '';
      if (s.steps) s.steps.forEach(function (q) {
        var xa = X(q[0]), xb = X(q[1]);
        if (xb - xa < 2) { xa -= 1; xb += 1; }
        d += 'M' + xa.toFixed(1) + ' ' + Y(q[2]).toFixed(1) + 'H' + xb.toFixed(1);
      });
      if (s.line) s.line.forEach(function (q, i) { d += (i ? 'L' : 'M') + X(q[0]).toFixed(1) + ' ' + Y(q[1]).toFixed(1); });
      if (d) el('path', {d: d, fill: 'none', stroke: s.color, 'stroke-width': s.width || 2,
                         'stroke-dasharray': s.dash || 'none', 'class': 'series'}, svg);
    });
    return svg;
  }
  function show(k, x, y) {
    var viewer = document.getElementById('viewer-' + k);
    if (!viewer) return;
    viewer.innerHTML = '';
    if (!D) { viewer.textContent = 'This report holds no sample records.'; return; }
    var s = D.cell;
    var px = Math.min(D.w - 1, Math.floor(x / s) * s + Math.floor(s / 2));
    var py = Math.min(D.h - 1, Math.floor(y / s) * s + Math.floor(s / 2));
    var p = py * D.w + px, pr = D.pairs[k];
    var A = recordsOf(pr.test, p), B = recordsOf(pr.ref, p);
    var head = document.createElement('p');
    head.className = 'ray-head';
    head.textContent = 'Pixel (' + px + ', ' + py + ')' +
      (s > 1 ? ', the centre of the ' + s + '\u00d7' + s + ' cell holding (' + x + ', ' + y + ')' : '') + ': ' +
      pr.test + ' has ' + A.length + ' records, ' + pr.ref + ' has ' + B.length + '; Corr pairing: ' + pr.pairing + '.';
    viewer.appendChild(head);
    var m = pr.px[p];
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
    if (!A.length && !B.length) {
      var n = document.createElement('p');
      n.textContent = 'No records at this pixel in either rendering (nothing along the ray contributed).';
      viewer.appendChild(n);
      return;
    }
    var all = A.concat(B);
    var x0 = Math.min.apply(null, all.map(function (r) { return r.t0; }));
    var x1 = Math.max.apply(null, all.map(function (r) { return r.t1; }));
    if (!(x1 > x0)) x1 = x0 + 1;
    var cmax = 0, amax = 0;
    all.forEach(function (r) { cmax = Math.max(cmax, r.r, r.g, r.b); amax = Math.max(amax, r.a); });
    if (!(cmax > 0)) cmax = 1;
    if (!(amax > 0)) amax = 1;
    function steps(R, key) { return R.map(function (r) { return [r.t0, r.t1, r[key]]; }); }
    function accLine(R) {
      if (!R.length) return [];
      var l = [], prev = 0;
      R.forEach(function (r) { l.push([r.t0, prev]); l.push([r.t1, r.acc]); prev = r.acc; });
      return l;
    }
    var legend = document.createElement('p');
    legend.className = 'note';
    legend.textContent = 'solid: ' + pr.test + ', dashed: ' + pr.ref +
      '. Each record is drawn over its depth interval [t0, t1]; colours are associated, as composited.';
    viewer.appendChild(legend);
    plot(viewer, 'sample colour R, G, B', [
      {steps: steps(A, 'r'), color: '#d62728'}, {steps: steps(A, 'g'), color: '#2ca02c'},
      {steps: steps(A, 'b'), color: '#1f77b4'},
      {steps: steps(B, 'r'), color: '#d62728', dash: '5 3'}, {steps: steps(B, 'g'), color: '#2ca02c', dash: '5 3'},
      {steps: steps(B, 'b'), color: '#1f77b4', dash: '5 3'}], x0, x1, 0, cmax);
    plot(viewer, 'sample opacity', [{steps: steps(A, 'a'), color: '#333'},
      {steps: steps(B, 'a'), color: '#ff7f0e', dash: '5 3'}], x0, x1, 0, amax);
    var hl = D.alphas.map(function (al) { return {v: al, color: '#888', label: '\u03b1 = ' + al}; });
    var vl = [];
    if (m) D.alphas.forEach(function (al, i) {
      var v = m[i];
      if (v[2] !== null) vl.push({t: v[2], color: '#333', label: 'NS ' + pr.test + ' = ' + v[0] + ' (\u03b1 ' + al + ')', row: 2 * i});
      if (v[3] !== null) vl.push({t: v[3], color: '#ff7f0e', label: 'NS ' + pr.ref + ' = ' + v[1] + ' (\u03b1 ' + al + ')', row: 2 * i + 1, dash: '5 3'});
    });
    plot(viewer, 'accumulated opacity', [{line: accLine(A), color: '#333'},
      {line: accLine(B), color: '#ff7f0e', dash: '5 3'}], x0, x1, 0, 1, hl, vl);
    viewer.setAttribute('data-pixel', px + ',' + py);
  }
  document.querySelectorAll('img.pick').forEach(function (img) {
    img.addEventListener('click', function (e) {
      var rect = img.getBoundingClientRect(), w = img.naturalWidth, h = img.naturalHeight;
      var x = Math.max(0, Math.min(w - 1, Math.floor((e.clientX - rect.left) / rect.width * w)));
      var y = Math.max(0, Math.min(h - 1, Math.floor((e.clientY - rect.top) / rect.height * h)));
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
  // rendering and check that its three ray plots appear; the verdict goes into
  // <html data-selftest="ok: ..."> and a <pre id="selftest"> (for headless browsers).
  function selftest() {
    var problems = errors.slice(), clicked = 0;
    document.querySelectorAll('img').forEach(function (img) {
      if (!img.complete || !img.naturalWidth) problems.push('broken image: ' + img.alt);
    });
    document.querySelectorAll('section.pair').forEach(function (sec) {
      var img = sec.querySelector('img.pick');
      if (!img || !D) return;
      var k = +img.getAttribute('data-pair'), pr = D.pairs[k], target = null;
      var ins = D.inputs[pr.test] || {}, ref = D.inputs[pr.ref] || {};
      for (var key0 in pr.px) {
        var v0 = pr.px[key0][0];
        if (ins[key0] && ref[key0] && v0 && v0[0] !== null && v0[1] !== null) { target = +key0; break; }
      }
      if (target === null) for (var key in ins) if (ref[key]) { target = +key; break; }
      if (target === null) for (var key2 in ins) { target = +key2; break; }
      if (target === null) for (var key3 in ref) { target = +key3; break; }
      if (target === null) return;
      var x = target % D.w, y = Math.floor(target / D.w), rect = img.getBoundingClientRect();
      img.dispatchEvent(new MouseEvent('click', {bubbles: true,
        clientX: rect.left + (x + 0.5) / D.w * rect.width, clientY: rect.top + (y + 0.5) / D.h * rect.height}));
      var v = document.getElementById('viewer-' + k);
      var plots = v.querySelectorAll('svg.plot').length, curves = v.querySelectorAll('path.series').length;
      var alphaLines = v.querySelectorAll('line.alpha-line').length;
      if (plots !== 3 || curves === 0 || alphaLines !== D.alphas.length || v.getAttribute('data-pixel') !== x + ',' + y)
        problems.push('pair ' + k + ': a click at pixel (' + x + ', ' + y + ') gave ' + plots + ' plots, ' + curves +
                      ' curves, ' + alphaLines + ' alpha lines, pixel ' + v.getAttribute('data-pixel'));
      else clicked++;
    });
    var result = problems.length ? 'fail: ' + problems.join('; ') : 'ok: ' + clicked + ' ray viewers';
    document.documentElement.setAttribute('data-selftest', result);
    var pre = document.createElement('pre');
    pre.id = 'selftest';
    pre.textContent = 'selftest ' + result;
    document.body.appendChild(pre);
  }
  window.addEventListener('load', function () { if (location.hash.indexOf('selftest') >= 0) selftest(); });
})();
)JS";

}  // namespace dvrdiff::metrics
