// Opens the viewer's page in Debian's headless Chromium (puppeteer-core, WebGL by SwiftShader),
// waits until `condition` (a JS expression of `i` = window.mcViewer.info()) holds, keeps the page
// open `settle` seconds more, saves a screenshot and prints info() as one JSON line.
//   NODE_PATH=services/viewer/web/node_modules node page_info.cjs URL CONDITION SCREENSHOT [TIMEOUT_S] [SETTLE_S]
// MC_VIEWER_STEPS (JSON): page actions, each waited for (see below).
// MC_VIEWER_RECONNECT=1: then drops the page's connection and waits for every layer again.
// Exit 0 with the JSON; 1 on a timeout (the last info() and the page's errors on stderr).
const puppeteer = require('puppeteer-core');

async function main() {
  const [url, condition, screenshot, timeoutS = '60', settleS = '0'] = process.argv.slice(2);
  const browser = await puppeteer.launch({
    executablePath: process.env.MC_CHROMIUM || '/usr/bin/chromium',
    headless: true,
    // WebGL by SwiftShader (no GPU here); the page composited in software, which is twice as fast
    // as SwiftShader compositing it (24 against 39 frames per second in bench_viewer)
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-gpu-compositing',
      '--window-size=1280,800', '--disable-dev-shm-usage'],
    defaultViewport: { width: 1280, height: 800 },
  });
  const errors = [];
  try {
    const page = await browser.newPage();
    page.on('pageerror', (e) => errors.push(String(e)));
    page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
    await page.goto(url, { waitUntil: 'load', timeout: 30000 });
    const deadline = Date.now() + Number(timeoutS) * 1000;
    let info = null;
    for (;;) {
      info = await page.evaluate(() => (window.mcViewer ? window.mcViewer.info() : null));
      // eslint-disable-next-line no-new-func
      if (info && new Function('i', `return (${condition});`)(info)) break;
      if (Date.now() > deadline) {
        process.stderr.write(`timeout waiting for ${condition}\nlast info: ${JSON.stringify(info)}\n` +
          `page errors: ${JSON.stringify(errors)}\n`);
        process.exitCode = 1;
        return;
      }
      await new Promise((r) => setTimeout(r, 200));
    }
    // MC_VIEWER_STEPS: [{do: JS run in the page, until: condition of i}, ...] after the first
    // condition, in order; info() after each step into `steps` of the output.
    const steps = JSON.parse(process.env.MC_VIEWER_STEPS || '[]');
    const stepInfo = [];
    for (const step of steps) {
      await page.evaluate(step.do);
      for (;;) {
        info = await page.evaluate(() => window.mcViewer.info());
        if (new Function('i', `return (${step.until});`)(info)) break;
        if (Date.now() > deadline) {
          process.stderr.write(`timeout in step ${JSON.stringify(step)}: ${JSON.stringify(info)}\n`);
          process.exitCode = 1;
          return;
        }
        await new Promise((r) => setTimeout(r, 100));
      }
      stepInfo.push(info);
    }
    if (process.env.MC_VIEWER_RECONNECT === '1') {  // drop the connection: everything must come again
      const before = info;
      await page.evaluate(() => window.mcViewer.reconnect());
      for (;;) {
        info = await page.evaluate(() => window.mcViewer.info());
        const again = ['model', 'scene', 'surfaces', 'footsteps', 'plan']
          .every((t) => !before.received[t] || info.received[t] > before.received[t]);
        if (info.connections >= 2 && info.connected && again && new Function('i', `return (${condition});`)(info)) break;
        if (Date.now() > deadline) {
          process.stderr.write(`timeout after reconnecting: ${JSON.stringify(info)}\n`);
          process.exitCode = 1;
          return;
        }
        await new Promise((r) => setTimeout(r, 200));
      }
      info.layerMessagesBeforeReconnect = before.layerMessages;
    }
    if (Number(settleS) > 0) {
      await new Promise((r) => setTimeout(r, Number(settleS) * 1000));
      info = await page.evaluate(() => window.mcViewer.info());
    }
    if (screenshot) await page.screenshot({ path: screenshot });
    process.stdout.write(JSON.stringify({ ...info, pageErrors: errors, steps: stepInfo }) + '\n');
  } finally {
    await browser.close();
  }
}
main().catch((e) => { process.stderr.write(String(e && e.stack || e) + '\n'); process.exitCode = 1; });
