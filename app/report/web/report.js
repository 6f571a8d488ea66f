// duet report.html: the charts (uPlot) and the time cursor shared by the charts and the video.
// The data is the page's <script id="duet-data">, written by `duet report` (app/report/html_report.cpp):
//   t        the rows' times (s), min/max-decimated per pixel column in C++
//   series   the values of every series, on those rows
//   charts   [{id, title, unit, labels, series (indices), hlines, note}]
(function () {
  'use strict';
  const data = JSON.parse(document.getElementById('duet-data').textContent);
  const report = { charts: [], cursor: null, ready: false };
  window.duetReport = report;
  if (!data.charts) { report.ready = true; return; }

  const palette = ['#0969da', '#cf222e', '#1a7f37', '#8250df', '#bf8700', '#1b7c83', '#e16f24', '#6e7781',
                   '#a475f9', '#4ac26b', '#fd8c73', '#54aeff', '#d4a72c', '#3192aa', '#ff80c8', '#2da44e',
                   '#953800', '#0550ae', '#82071e'];
  const video = document.getElementById('video');
  const readout = document.getElementById('cursor');
  const container = document.getElementById('charts');
  const note = document.getElementById('decimation');
  if (note) note.textContent = 'Log: ' + data.rows + ' rows; drawn: ' + data.shown +
    ' (the minimum and maximum of each pixel column, so no peak is lost).';

  const fmt = v => (v == null || !isFinite(v)) ? '—' : Math.abs(v) >= 1e4 || (v !== 0 && Math.abs(v) < 1e-3)
    ? v.toExponential(3) : v.toPrecision(4);
  const chartWidth = () => Math.max(320, container.clientWidth - 8);

  // the band / limit lines and the time cursor, over the series
  function overlay(u, chart) {
    const ctx = u.ctx;
    const { left, top, width, height } = u.bbox;
    ctx.save();
    ctx.lineWidth = Math.max(1, devicePixelRatio);
    ctx.strokeStyle = '#57606a';
    ctx.setLineDash([6, 4]);
    for (const h of chart.hlines) {
      const y = u.valToPos(h, 'y', true);
      if (y < top || y > top + height) continue;
      ctx.beginPath(); ctx.moveTo(left, y); ctx.lineTo(left + width, y); ctx.stroke();
    }
    if (report.cursor != null) {
      const x = u.valToPos(report.cursor, 'x', true);
      if (x >= left && x <= left + width) {
        ctx.setLineDash([]);
        ctx.strokeStyle = '#cf222e';
        ctx.lineWidth = 2 * Math.max(1, devicePixelRatio);
        ctx.beginPath(); ctx.moveTo(x, top); ctx.lineTo(x, top + height); ctx.stroke();
      }
    }
    ctx.restore();
  }

  function setCursor(t, fromVideo) {
    report.cursor = t;
    if (readout) readout.textContent = 't = ' + t.toFixed(3) + ' s';
    if (video && !fromVideo && isFinite(t)) {
      const d = isFinite(video.duration) ? video.duration : t;
      video.currentTime = Math.max(0, Math.min(t, d));
    }
    for (const u of report.charts) u.redraw(false, false);
  }
  report.setCursor = setCursor;

  function makeChart(chart) {
    const div = document.createElement('div');
    div.className = 'chart';
    div.id = 'chart-' + chart.id;
    container.appendChild(div);
    const series = [{ label: 't (s)', value: (u, v) => v == null ? '—' : v.toFixed(3) }];
    chart.labels.forEach((label, i) => series.push({
      label, stroke: palette[i % palette.length], width: 1, value: (u, v) => fmt(v) }));
    const columns = [data.t].concat(chart.series.map(k => data.series[k]));
    const hl = chart.hlines;
    const opts = {
      title: chart.title, width: chartWidth(), height: 260, series,
      scales: { x: { time: false }, y: { range: (u, min, max) => {
        if (min == null || max == null) { min = -1; max = 1; }
        for (const h of hl) { min = Math.min(min, h); max = Math.max(max, h); }
        const pad = (max - min) * 0.05 || 1;
        return [min - pad, max + pad];
      } } },
      axes: [{ label: 't (s)' }, { label: chart.unit, size: 60 }],
      cursor: { sync: { key: 'duet' }, drag: { x: true, y: false } },
      hooks: { draw: [u => overlay(u, chart)] },
    };
    const u = new uPlot(opts, columns, div);
    // a click (not a drag, which zooms) puts the time cursor there and seeks the video
    let down = null;
    u.over.addEventListener('mousedown', e => { down = [e.clientX, e.clientY]; });
    u.over.addEventListener('mouseup', e => {
      if (!down) return;
      const moved = Math.hypot(e.clientX - down[0], e.clientY - down[1]);
      down = null;
      if (moved > 3) return;
      const rect = u.over.getBoundingClientRect();
      setCursor(u.posToVal(e.clientX - rect.left, 'x'), false);
    });
    if (chart.note) {
      const p = document.createElement('p');
      p.className = 'chart-note';
      p.textContent = chart.note;
      div.appendChild(p);
    }
    return u;
  }

  for (const chart of data.charts) report.charts.push(makeChart(chart));
  window.addEventListener('resize', () => {
    for (const u of report.charts) u.setSize({ width: chartWidth(), height: 260 });
  });
  if (video) video.addEventListener('timeupdate', () => setCursor(video.currentTime, true));
  report.readyAt = performance.now();  // ms from the start of navigation to the charts drawn
  report.ready = true;
})();
