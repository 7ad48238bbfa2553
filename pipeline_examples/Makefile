# Converts every glTF model in a folder to its textures, under make -j, rebuilding only what
# changed: for each MODEL (.gltf or .glb, at any depth under ASSETS), OUT/MODEL.oct (uv2oct's
# defaults: the editing texture, to paint on) and OUT/MODEL.octr (oct-mip | oct-pack: the render
# texture), OUT mirroring the folders under ASSETS.
#
# Usage: make -f pipeline_examples/Makefile ASSETS=FOLDER [OUT=build/assets] [BIN=build/bin] [-j N]
#        [UV2OCT_ARGS='--parts mesh ...'] [clean]
#
# Dependencies: a model's .oct depends on the model and on every file under the model's folder
# (its buffers and maps: uv2oct reads none outside that folder unless --allow-outside-paths is
# given), and on uv2oct itself; its .octr on the .oct and the two tools. That over-approximates
# (a flat folder of many models rebuilds them all when one map changes) but is never stale.
# Each tool writes its output whole or not at all, and .DELETE_ON_ERROR removes what a failed
# pipe leaves, so an interrupted make resumes where it stopped.
SHELL := bash
.SHELLFLAGS := -eo pipefail -c
.DELETE_ON_ERROR:
.SUFFIXES:

BIN ?= build/bin
OUT ?= build/assets
UV2OCT_ARGS ?=
ifndef ASSETS
$(error ASSETS=FOLDER is required: the folder of glTF models to convert)
endif
ASSETS := $(patsubst %/,%,$(ASSETS))
ifneq ($(filter $(abspath $(ASSETS))/%,$(abspath $(OUT))/),)
$(error OUT=$(OUT) is inside ASSETS=$(ASSETS): the outputs would become the models' dependencies)
endif

MODELS := $(sort $(shell find $(ASSETS) -type f \( -name '*.gltf' -o -name '*.glb' \)))
# A model's output stem: its path under ASSETS without the extension, under OUT.
stem = $(OUT)/$(basename $(patsubst $(ASSETS)/%,%,$1))
RENDER_TEXTURES := $(foreach m,$(MODELS),$(call stem,$m).octr)

all: $(RENDER_TEXTURES)

define model_rules
$(call stem,$1).oct: $1 $(shell find $(dir $1) -type f) $(BIN)/uv2oct
	@mkdir -p $$(@D)
	$(BIN)/uv2oct $1 -q $(UV2OCT_ARGS) -o $$@
$(call stem,$1).octr: $(call stem,$1).oct $(BIN)/oct-mip $(BIN)/oct-pack
	$(BIN)/oct-mip $$< -q -o - | $(BIN)/oct-pack - -q -o $$@
endef
$(foreach m,$(MODELS),$(eval $(call model_rules,$m)))

clean:
	rm -f $(RENDER_TEXTURES) $(RENDER_TEXTURES:.octr=.oct)

.PHONY: all clean
