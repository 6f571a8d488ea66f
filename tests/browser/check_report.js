// Opens duet's report pages in Debian's chromium (headless, driven through the DevTools protocol by
// puppeteer-core) and checks what a person would look at:
//   run pages:        no console error; one row per expect: line of summary.json with its pass/fail;
//                     every chart drawn (its canvas has ink); the video plays; a click on a chart
//                     moves the video's currentTime to the time under the pointer; a screenshot that
//                     is not blank
//   collection pages: no console error; one row per run, each link to an existing report
//
//   node check_report.js --out DIR [--chromium /usr/bin/chromium] \
//        run:NAME:RUN_DIR ... collection:NAME:PAGE_FILE:ROWS ...
// Prints one line per check; exits 1 when any fails.
'use strict';
const fs = require('fs');
const path = require('path');
const puppeteer = require('puppeteer-core');

const argv = process.argv.slice(2);
let out = '.', chromium = '/usr/bin/chromium';
const pages = [];
for (let i = 0; i < argv.length; ++i) {
  if (argv[i] === '--out') out = argv[++i];
  else if (argv[i] === '--chromium') chromium = argv[++i];
  else pages.push(argv[i]);
}
let failures = 0;
function check(ok, what) {
  console.log((ok ? 'ok    ' : 'FAIL  ') + what);
  if (!ok) ++failures;
}

async function open(browser, file) {
  const page = await browser.newPage();
  await page.setViewport({ width: 1400, height: 1000 });
  const errors = [];
  page.on('console', m => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', e => errors.push(String(e)));
  page.on('requestfailed', r => errors.push('request failed: ' + r.url()));
  await page.goto('file://' + path.resolve(file), { waitUntil: 'load' });
  await page.waitForFunction('window.duetReport && window.duetReport.ready', { timeout: 20000 });
  return { page, errors };
}

// the screenshot is not blank: it has many colours and few of its pixels are the page's white
async function screenshot(page, name) {
  const file = path.join(out, name + '.png');
  const b64 = await page.screenshot({ encoding: 'base64', fullPage: false });
  fs.writeFileSync(file, Buffer.from(b64, 'base64'));
  const stats = await page.evaluate(async src => {
    const img = new Image();
    img.src = 'data:image/png;base64,' + src;
    await img.decode();
    const c = document.createElement('canvas');
    c.width = img.width; c.height = img.height;
    const ctx = c.getContext('2d');
    ctx.drawImage(img, 0, 0);
    const d = ctx.getImageData(0, 0, c.width, c.height).data;
    const colours = new Set();
    let white = 0;
    for (let i = 0; i < d.length; i += 4) {
      colours.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
      if (d[i] > 250 && d[i + 1] > 250 && d[i + 2] > 250) ++white;
    }
    return { colours: colours.size, whiteFraction: white / (d.length / 4) };
  }, b64);
  check(stats.colours > 20 && stats.whiteFraction < 0.995,
        `${name}: screenshot ${file} not blank (${stats.colours} colours, ${(100 * stats.whiteFraction).toFixed(1)} % white)`);
}

async function checkRun(browser, name, dir) {
  const summary = JSON.parse(fs.readFileSync(path.join(dir, 'summary.json'), 'utf8'));
  const { page, errors } = await open(browser, path.join(dir, 'report.html'));
  const readyAt = await page.evaluate(() => window.duetReport.readyAt);
  console.log(`info  ${name}: charts drawn ${readyAt.toFixed(0)} ms after navigation started; ` +
              `report.html ${(fs.statSync(path.join(dir, 'report.html')).size / 1e6).toFixed(2)} MB`);
  // expect: rows
  const rows = await page.$$eval('tr.expect-row', trs => trs.map(tr => ({
    text: tr.querySelector('td.expect code').textContent, pass: tr.dataset.pass === 'true',
    shown: tr.querySelector('.verdict-cell').textContent })));
  check(rows.length === summary.verdict.length, `${name}: ${rows.length} expect: rows, summary.json has ${summary.verdict.length}`);
  summary.verdict.forEach((v, i) => {
    const r = rows[i] || {};
    check(r.text === v.expect && r.pass === v.pass && r.shown === (v.pass ? 'pass' : 'FAIL'),
          `${name}: row ${i} "${v.expect}" shows ${r.shown}, summary.json says ${v.pass ? 'pass' : 'FAIL'}`);
  });
  const overall = await page.$eval('#overall', e => e.textContent);
  check(overall === (summary.pass ? 'PASS' : 'FAIL'), `${name}: overall verdict ${overall}`);
  // every chart drawn: its canvas has coloured ink (the series; axes, grid and band lines are grey)
  const charts = await page.evaluate(() => window.duetReport.charts.map(u => {
    const c = u.ctx.canvas;
    const d = u.ctx.getImageData(0, 0, c.width, c.height).data;
    let ink = 0;
    for (let i = 0; i < d.length; i += 4)
      ink += d[i + 3] > 128 && Math.max(d[i], d[i + 1], d[i + 2]) - Math.min(d[i], d[i + 1], d[i + 2]) > 60;
    return { title: u.root.querySelector('.u-title').textContent, ink, points: u.data[0].length, plotWidth: u.bbox.width };
  }));
  const expected = JSON.parse(await page.$eval('#duet-data', e => e.textContent)).charts.length;
  // a log with the joint speeds: the torques are drawn against the T-N curve at speed
  const speeds = fs.readFileSync(path.join(dir, 'log.csv'), 'utf8').slice(0, 20000).split('\n')[0].includes(',qd_');
  const torque = charts.find(c => c.title.startsWith('Torques'));
  check(torque && torque.title.includes(speeds ? "T-N limit at the joint's speed" : 'τ_max'),
        `${name}: torques ${speeds ? 'against the T-N curve at the logged speeds' : 'against τ_max'}: "${torque && torque.title}"`);
  check(charts.length === expected && expected >= 5, `${name}: ${charts.length} charts of ${expected}`);
  // a series drawn across the plot inks at least about its width in pixels, even a flat one
  for (const c of charts)
    check(c.ink > 0.8 * c.plotWidth && c.points > 1,
          `${name}: chart "${c.title}" drawn (${c.ink} coloured pixels over a plot ${c.plotWidth.toFixed(0)} px wide, ${c.points} rows)`);
  await videoChecks(page, name, dir);
  check(errors.length === 0, `${name}: no console error${errors.length ? ': ' + errors.join(' | ') : ''}`);
  await screenshot(page, name);
  await page.close();
}

// the video plays, and a click on a chart seeks it to the time under the pointer
async function videoChecks(page, name, dir) {
  const hasVideo = await page.$('#video');
  const runHasVideo = fs.existsSync(path.join(dir, 'video.mp4'));
  check(!!hasVideo === runHasVideo, `${name}: the page ${hasVideo ? 'has' : 'has no'} video, the run ${runHasVideo ? 'has' : 'has none'}`);
  if (!hasVideo) return;
  const src = await page.$eval('#video', v => v.getAttribute('src'));
  console.log(`info  ${name}: the video is ${src.startsWith('data:') ? 'embedded' : 'referenced: ' + src}`);
  const played = await page.evaluate(async () => {
    const v = document.getElementById('video');
    if (v.readyState < 2) await new Promise(r => v.addEventListener('loadeddata', r, { once: true }));
    await v.play();
    const t0 = v.currentTime;
    await new Promise(r => setTimeout(r, 1200));
    v.pause();
    return { t0, t1: v.currentTime, duration: v.duration };
  });
  check(played.t1 > played.t0, `${name}: the video plays (currentTime ${played.t0.toFixed(2)} → ${played.t1.toFixed(2)} s of ${played.duration.toFixed(1)} s)`);
  // click at 60 % of the first chart's plot area
  const chart = await page.$('.chart .u-over');
  await chart.scrollIntoView();
  const box = await chart.boundingBox();
  const x = box.x + 0.6 * box.width, y = box.y + 0.5 * box.height;
  const expected = await page.evaluate(px => {
    const u = window.duetReport.charts[0];
    return u.posToVal(px - u.over.getBoundingClientRect().left, 'x');
  }, x);
  const seeked = page.evaluate(() => new Promise(r =>
    document.getElementById('video').addEventListener('seeked', r, { once: true })));
  await page.mouse.click(x, y);
  await Promise.race([seeked, new Promise(r => setTimeout(r, 5000))]);
  const now = await page.evaluate(() => document.getElementById('video').currentTime);
  const target = Math.min(expected, played.duration);
  check(Math.abs(now - target) < 0.15 && Math.abs(now - played.t1) > 0.5,
        `${name}: a click on the chart at t = ${expected.toFixed(2)} s seeks the video to ${now.toFixed(2)} s`);
}

async function checkCollection(browser, name, file, rowsExpected) {
  const { page, errors } = await open(browser, file);
  const links = await page.$$eval('tr.run-row', trs => trs.map(tr => {
    const a = tr.querySelector('a.run-link');
    return a ? a.getAttribute('href') : null;
  }));
  check(links.length === rowsExpected, `${name}: ${links.length} rows, expected ${rowsExpected}`);
  for (const href of links)
    check(href && fs.existsSync(path.join(path.dirname(file), decodeURI(href))), `${name}: row links to ${href}, which exists`);
  check(errors.length === 0, `${name}: no console error${errors.length ? ': ' + errors.join(' | ') : ''}`);
  await screenshot(page, name);
  await page.close();
}

(async () => {
  fs.mkdirSync(out, { recursive: true });
  const browser = await puppeteer.launch({
    executablePath: chromium, headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--autoplay-policy=no-user-gesture-required', '--allow-file-access-from-files'],
  });
  try {
    for (const p of pages) {
      const [kind, name, target, rows] = p.split(':');
      if (kind === 'run') await checkRun(browser, name, target);
      else if (kind === 'collection') await checkCollection(browser, name, target, Number(rows));
      else check(false, 'unknown page argument ' + p);
    }
  } finally {
    await browser.close();
  }
  console.log(failures ? `${failures} check(s) failed` : 'all checks passed');
  process.exit(failures ? 1 : 0);
})().catch(e => { console.error(e); process.exit(1); });
