// The few worker-only globals the workers use, declared beside the DOM library the whole
// program is checked against (lib "webworker" conflicts with "dom" in one program; see
// tsconfig.json). Only what web/*-worker.js and web/sw.js touch.

/** Synchronous file reads, in dedicated workers only. */
declare class FileReaderSync {
  readAsArrayBuffer(blob: Blob): ArrayBuffer;
}

/** A service worker's install and activate events. */
interface ExtendableEvent extends Event {
  waitUntil(promise: Promise<unknown>): void;
}

/** A service worker's fetch event. */
interface FetchEvent extends ExtendableEvent {
  readonly request: Request;
  respondWith(response: Response | Promise<Response>): void;
}

/** What web/sw.js uses of its global scope. */
interface ServiceWorkerScope {
  skipWaiting(): Promise<void>;
  readonly clients: { claim(): Promise<void> };
  addEventListener(type: "install" | "activate", listener: (e: ExtendableEvent) => void): void;
  addEventListener(type: "fetch", listener: (e: FetchEvent) => void): void;
}
