// The dashboard on a tablet (dashboard_e2e.mjs): every page at 1024x768 and 768x1024 without
// sideways scrolling, in the normal and the high-contrast theme (the "◐ Contrast" toggle, kept
// across a reload); screenshots of each to $G2U_ARTIFACTS for a person to look at.
import { join } from 'node:path';
import { ART, check, sleep } from './e2e_lib.mjs';

const SIZES = [
  { name: 'landscape', width: 1024, height: 768 },
  { name: 'portrait', width: 768, height: 1024 },
];

// what is wider than the window: the page's scroll width and the elements that stick out
const overflow = (page) => page.evaluate(() => {
  const w = window.innerWidth;
  const out = [...document.querySelectorAll('body *')]
    .filter((e) => e.getBoundingClientRect().right > w + 1 && getComputedStyle(e).position !== 'fixed')
    .slice(0, 4)
    .map((e) => `${e.tagName.toLowerCase()}${e.className && typeof e.className === 'string' ? `.${e.className.split(' ')[0]}` : ''}`);
  return { scroll: document.documentElement.scrollWidth, inner: w, out };
});

async function show(page, base, hash, ready) {
  await page.goto(`${base}/${hash}`);
  await page.waitForSelector(ready, { timeout: 10000 });
  await sleep(600); // plots and the 3D view size themselves to their containers
}

export async function tablet_checks(page, base, session_id) {
  const pages = [
    ['live', '#/live', '[data-testid=hand3d] canvas'],
    ['calibration', '#/calibration', '[data-testid=cal-step]'],
    ['sessions', '#/sessions', '[data-testid=sessions-table]'],
    ...(session_id ? [['review', `#/sessions/${session_id}`, '[data-testid=review-plot] canvas']] : []),
    ['settings', '#/settings', '[data-testid=settings-form]'],
  ];
  const misfits = [];
  try {
    for (const theme of ['normal', 'contrast']) {
      for (const size of SIZES) {
        await page.setViewportSize({ width: size.width, height: size.height });
        for (const [name, hash, ready] of pages) {
          await show(page, base, hash, ready);
          const now = await page.evaluate(() => document.documentElement.dataset.theme);
          if (now !== theme) {
            await page.click('[data-testid=theme-toggle]');
            await sleep(200);
          }
          const o = await overflow(page);
          if (o.scroll > o.inner) misfits.push(`${theme} ${size.width}x${size.height} ${name}: ${o.scroll} > ${o.inner} (${o.out.join(', ')})`);
          await page.screenshot({ path: join(ART, `tablet_${size.name}_${theme}_${name}.png`), fullPage: name !== 'live' });
        }
      }
      if (theme === 'normal') {
        await page.click('[data-testid=theme-toggle]');
        await page.reload();
        await page.waitForSelector('[data-testid=theme-toggle]');
        const kept = await page.evaluate(() => ({ theme: document.documentElement.dataset.theme, stored: localStorage.getItem('g2u.theme'),
          bg: getComputedStyle(document.documentElement).backgroundColor }));
        check(kept.theme === 'contrast' && kept.stored === 'contrast' && kept.bg === 'rgb(255, 255, 255)',
          `tablet: the high-contrast toggle is kept across a reload (${kept.theme}, stored ${kept.stored}, background ${kept.bg})`);
      }
    }
    check(misfits.length === 0, `tablet: no page scrolls sideways at 1024x768 and 768x1024, in either theme (${pages.length} pages)${misfits.length ? `: ${misfits.join('; ')}` : ''}`);
  } finally {
    // back to the normal theme and the desktop window for the steps that follow
    if ((await page.evaluate(() => document.documentElement.dataset.theme).catch(() => '')) === 'contrast') await page.click('[data-testid=theme-toggle]').catch(() => {});
    await page.setViewportSize({ width: 1280, height: 720 });
  }
}
