// Push-to-talk: hold the "hold to talk" button (or the V key) to speak a command. The browser
// records (getUserMedia + Web Audio), sends a WAV to POST /api/voice, and the transcript lands
// in the command box for the operator to accept (run / Enter) or edit. A spoken stop / hold /
// land is carried out by the server at once. STOP and Esc stay as they are.
"use strict";

(() => {
  const MAX_SECONDS = 15;  // the server takes up to 2 MiB
  const talk = document.getElementById("talk");
  let rec = null;  // {stream, ctx, node, source, chunks, rate, timer}

  async function startTalk() {
    if (rec) return;
    if (!navigator.mediaDevices || !navigator.mediaDevices.getUserMedia) {
      localNote("voice: this browser gives the page no microphone (it needs http://127.0.0.1 or https)", "error");
      return;
    }
    rec = { chunks: [], starting: true };
    const mine = rec;
    try {
      const stream = await navigator.mediaDevices.getUserMedia(
        { audio: { channelCount: 1, echoCancellation: false, noiseSuppression: false, autoGainControl: true } });
      const ctx = new AudioContext();
      const source = ctx.createMediaStreamSource(stream);
      const node = ctx.createScriptProcessor(4096, 1, 1);
      node.onaudioprocess = (ev) => { mine.chunks.push(new Float32Array(ev.inputBuffer.getChannelData(0))); };
      source.connect(node); node.connect(ctx.destination);
      Object.assign(mine, { stream, ctx, node, source, rate: ctx.sampleRate, starting: false });
      mine.timer = setTimeout(stopTalk, MAX_SECONDS * 1000);
      talk.classList.add("held"); talk.textContent = "listening… release to send";
      if (mine.cancelled) stopTalk();
    } catch (err) {
      rec = null;
      localNote(`voice: no microphone (${err.name || err})`, "error");
    }
  }

  function wav(chunks, rate) {
    const n = chunks.reduce((a, c) => a + c.length, 0);
    const buf = new ArrayBuffer(44 + 2 * n), v = new DataView(buf);
    const str = (o, s) => { for (let i = 0; i < s.length; i++) v.setUint8(o + i, s.charCodeAt(i)); };
    str(0, "RIFF"); v.setUint32(4, 36 + 2 * n, true); str(8, "WAVE"); str(12, "fmt ");
    v.setUint32(16, 16, true); v.setUint16(20, 1, true); v.setUint16(22, 1, true);
    v.setUint32(24, rate, true); v.setUint32(28, 2 * rate, true); v.setUint16(32, 2, true);
    v.setUint16(34, 16, true); str(36, "data"); v.setUint32(40, 2 * n, true);
    let o = 44;
    for (const c of chunks) for (let i = 0; i < c.length; i++, o += 2) {
      const x = Math.max(-1, Math.min(1, c[i])); v.setInt16(o, x < 0 ? x * 32768 : x * 32767, true);
    }
    return new Blob([buf], { type: "audio/wav" });
  }

  async function stopTalk() {
    if (!rec) return;
    if (rec.starting) { rec.cancelled = true; return; }
    const { stream, ctx, node, source, chunks, rate, timer } = rec;
    rec = null;
    clearTimeout(timer);
    source.disconnect(); node.disconnect(); stream.getTracks().forEach((t) => t.stop()); ctx.close();
    talk.classList.remove("held"); talk.textContent = "hearing…";
    try {
      const headers = { "Content-Type": "audio/wav" };
      if (TOKEN) headers["X-Multibot-Token"] = TOKEN;
      const res = await fetch("/api/voice", { method: "POST", headers, body: wav(chunks, rate) });
      const data = await res.json().catch(() => ({ reason: res.statusText }));
      if (data.status === "stopped") {
        localNote(`heard "${data.transcript}": ${data.override.toUpperCase()} done`, "warning");
      } else if (data.status === "heard" && data.transcript) {
        const input = $("command");
        input.value = data.transcript;
        input.classList.toggle("unsure", !data.confident);
        input.dataset.confidence = data.confidence;
        input.focus();
        localNote(`heard "${data.transcript}" (confidence ${data.confidence.toFixed(2)})` +
          (data.confident ? ": run or edit it" : ": not sure, check it before you run it"), "info");
      } else if (data.status === "heard") {
        localNote("voice: nothing recognised; hold the button and speak again", "warning");
      } else {
        localNote(`voice: ${data.reason || "failed"}`, "error");
      }
    } catch (err) {
      localNote(`voice: not sent (${err})`, "error");
    } finally {
      talk.textContent = "hold to talk";
    }
  }

  talk.addEventListener("pointerdown", (ev) => { ev.preventDefault(); startTalk(); });
  talk.addEventListener("pointerup", stopTalk);
  talk.addEventListener("pointerleave", stopTalk);
  talk.addEventListener("pointercancel", stopTalk);
  document.addEventListener("keydown", (ev) => {
    if (ev.key.toLowerCase() === "v" && !ev.repeat && !typing()) { ev.preventDefault(); startTalk(); }
  });
  document.addEventListener("keyup", (ev) => { if (ev.key.toLowerCase() === "v") stopTalk(); });
  $("command").addEventListener("input", (ev) => ev.target.classList.remove("unsure"));
})();
