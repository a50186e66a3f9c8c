// node screenshot.mjs URL OUT.png [WIDTH HEIGHT]: open URL (tests/viewer/view.html) in headless Chromium
// (software WebGL: SwiftShader), wait for window.fxtexResult, save a screenshot, print the result as JSON.
import puppeteer from "puppeteer-core";

const [url, shot, width = "800", height = "600"] = process.argv.slice(2);
const browser = await puppeteer.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  headless: true,
  args: ["--no-sandbox", "--use-gl=angle", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
         "--ignore-gpu-blocklist", "--disable-dev-shm-usage", `--window-size=${width},${height}`],
});
try {
  const page = await browser.newPage();
  await page.setViewport({ width: Number(width), height: Number(height) });
  const log = [];
  page.on("console", (m) => log.push(`${m.type()}: ${m.text()}`));
  page.on("pageerror", (e) => log.push(`pageerror: ${e.message}`));
  page.on("requestfailed", (r) => log.push(`requestfailed: ${r.url()}`));
  await page.goto(url, { waitUntil: "load", timeout: 60000 });
  await page.waitForFunction("window.fxtexResult !== undefined", { timeout: 120000, polling: 200 });
  const result = await page.evaluate(() => window.fxtexResult);
  await page.screenshot({ path: shot });
  console.log(JSON.stringify({ ...result, log }));
} finally {
  await browser.close();
}
