// Development aid: a full-page screenshot of a URL (after accepting the consent).
//   node tests/e2e/shot.mjs http://127.0.0.1:8080 /results/varying-number /tmp/out.png [width]
import { chromium } from 'playwright-core';
const [base, path, out, width] = process.argv.slice(2);
const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: ['--no-sandbox', '--disable-gpu'] });
const page = await browser.newPage({ viewport: { width: Number(width || 1100), height: 900 } });
await page.goto(base + '/consent?next=/');
await page.getByRole('button', { name: /accept/i }).click();
await page.goto(base + path);
await page.screenshot({ path: out, fullPage: true });
await browser.close();
