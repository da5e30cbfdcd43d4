// node shot.js URL OUT.png WAIT_MS [WIDTHxHEIGHT] [TIME_FRACTION]: the Rerun web viewer in headless Chromium.
const { chromium } = require('playwright-core');
(async () => {
  const [url, out, wait, size, fraction] = process.argv.slice(2);
  const [w, h] = (size || '1920x1080').split('x').map(Number);
  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true,
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist',
           '--disable-background-networking', '--disable-component-update', '--disable-sync', '--no-first-run',
           '--disable-quic'] });
  const page = await browser.newPage({ viewport: { width: w, height: h } });
  const logs = [];
  page.on('console', m => logs.push(`${m.type()}: ${m.text()}`));
  await page.goto(url);
  await page.waitForTimeout(Number(wait));
  if (fraction) {
    await page.keyboard.press('Space');  // pause
    // The time bar runs along the bottom, from 13 % to 89 % of the width.
    await page.mouse.click(w * (0.13 + 0.76 * Number(fraction)), h - 14);
    await page.waitForTimeout(5000);
  }
  await page.screenshot({ path: out });
  if (process.env.SHOT_LOG) require('fs').writeFileSync(process.env.SHOT_LOG, logs.join('\n'));
  await browser.close();
})();
