# The two commands of the README. Both install what is missing and skip what is there.
.PHONY: run test web dist pack bench

run:        ## build the web app and serve it on 127.0.0.1 (prints the URL)
	scripts/run.sh

test:       ## every suite: fmt, clippy (native + wasm32), native, wasm-in-Chromium, browser e2e
	scripts/test.sh

web:        ## only build the web bundle into web/pkg (and the engine alone into web/pkg-engine)
	scripts/build-web.sh

dist:       ## one folder to upload (dist/web/, and dist/refinery-web.zip): app, widgets, iframe page, examples
	scripts/dist.sh

pack:       ## the packages into dist/pack/: the npm tarball (refinery-mesh) and the Python wheel (refinery_mesh)
	scripts/setup.sh test
	scripts/pack.sh
