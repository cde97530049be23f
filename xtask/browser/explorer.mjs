// The explorer in a real browser (Debian's chromium driven by playwright-core): load the page,
// move the H_ao slider, wait for the update, compare the displayed knee peak torque with
// /api/specs for the same walk (the estimate, then the simulation once the sliders rest),
// check the console has no errors, save a screenshot.
// Usage: node explorer.mjs URL SCREENSHOT.png   (run by `cargo xtask browser-test`)
import { chromium } from "playwright-core";

const [url, screenshot] = process.argv.slice(2);
if (!url || !screenshot) {
  console.error("usage: node explorer.mjs URL SCREENSHOT.png");
  process.exit(2);
}
const fail = (message) => {
  console.error(`browser-test: FAILED: ${message}`);
  process.exitCode = 1;
};

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  args: ["--no-sandbox", "--disable-gpu"],
});
const errors = [];
try {
  const page = await browser.newPage({ viewport: { width: 1400, height: 1500 } });
  page.on("console", (m) => { if (m.type() === "error") errors.push(`console: ${m.text()}`); });
  page.on("pageerror", (e) => errors.push(`page error: ${e.message}`));
  page.on("requestfailed", (r) => errors.push(`request failed: ${r.url()}`));
  const t0 = Date.now();
  await page.goto(url, { waitUntil: "load" });
  const status = page.locator("#status");
  await page.waitForSelector('#status[data-updates="1"][data-state="idle"]', { timeout: 30000 });
  console.log(`first plan and estimate shown after ${Date.now() - t0} ms`);
  const before = Number(await page.locator("#spec-knee_r-peak_torque").getAttribute("data-value"));
  const h0 = Number(await page.locator("#p-H_ao").inputValue());

  // Move the slider the way a user does: focus it and press the arrow key.
  await page.focus("#p-H_ao");
  for (let i = 0; i < 4; i++) await page.keyboard.press("ArrowRight");
  const h1 = Number(await page.locator("#p-H_ao").inputValue());
  if (!(h1 > h0)) fail(`the H_ao slider did not move (${h0} -> ${h1})`);
  const t1 = Date.now();
  await page.waitForFunction((h) => {
    const s = document.getElementById("status");
    if (s.dataset.state !== "idle" || !s.dataset.walk) return false;
    return JSON.parse(s.dataset.walk).H_ao === h;
  }, h1, { timeout: 30000 });
  console.log(`H_ao ${h0} -> ${h1} m: page updated in ${Date.now() - t1} ms`);

  const walk = JSON.parse(await status.getAttribute("data-walk"));
  const shown = Number(await page.locator("#spec-knee_r-peak_torque").getAttribute("data-value"));
  const text = await page.locator("#spec-knee_r-peak_torque").textContent();
  const api = await (await fetch(new URL("/api/specs", url), {
    method: "POST", headers: { "content-type": "application/json" },
    body: JSON.stringify({ walk, simulate: false }),
  })).json();
  const knee = api.specs.find((s) => s.joint === "knee_r").peak_torque;
  console.log(`knee_r peak torque (estimate): page ${text} (${shown}), /api/specs ${knee}, before the move ${before}`);
  if (shown !== knee) fail(`displayed estimate ${shown} != /api/specs ${knee}`);
  if (shown === before) fail("the knee peak torque did not change with H_ao");

  // The simulation follows when the sliders rest.
  const sims = Number(await status.getAttribute("data-simulations"));
  const t2 = Date.now();
  await page.waitForFunction((n) => Number(document.getElementById("status").dataset.simulations) > n
    && document.getElementById("spec-source").dataset.simulated === "true", sims, { timeout: 120000 });
  const simShown = Number(await page.locator("#spec-knee_r-peak_torque").getAttribute("data-value"));
  const simApi = await (await fetch(new URL("/api/specs", url), {
    method: "POST", headers: { "content-type": "application/json" },
    body: JSON.stringify({ walk, simulate: true }),
  })).json();
  const simKnee = simApi.specs.find((s) => s.joint === "knee_r").peak_torque;
  console.log(`knee_r peak torque (simulated, ${Date.now() - t2} ms after the rest): page ${simShown}, /api/specs ${simKnee}`);
  if (simShown !== simKnee) fail(`displayed simulation ${simShown} != /api/specs ${simKnee}`);

  await page.waitForTimeout(300); // one more animation frame of the stick figure
  await page.screenshot({ path: screenshot, fullPage: true });
  console.log(`screenshot: ${screenshot}`);
} finally {
  await browser.close();
}
if (errors.length) fail(`the console has errors:\n  ${errors.join("\n  ")}`);
else console.log("console: no errors");
if (!process.exitCode) console.log("browser-test: ok");
