"""Rebuild the PyTorch reference from an exported ONNX file (config from its `signature.*`
metadata, weights from its initializers, Identity aliases resolved), so any file can be
checked against torch without knowing how it was made."""
import json

import onnx
import torch
from onnx import numpy_helper

from signature_config import ConvSpec, SignatureConfig
from signature_model import SignatureDenoiser

INT_KEYS = ["d_motion", "d_audio", "d_text", "n_layers", "n_heads", "d_ff", "d_global", "window", "overlap",
            "audio_sample_rate", "fps", "diffusion_steps", "max_len"]


def config_from_metadata(proto: onnx.ModelProto) -> SignatureConfig:
    meta = {p.key[len("signature."):]: p.value for p in proto.metadata_props if p.key.startswith("signature.")}
    convs = [ConvSpec(*c) for c in json.loads(meta["audio_convs"])]
    return SignatureConfig(**{k: int(meta[k]) for k in INT_KEYS}, noise_schedule=meta["noise_schedule"],
                           audio_convs=convs, vocab=json.loads(meta["vocab"]))


def state_dict_from_initializers(proto: onnx.ModelProto) -> dict:
    tensors = {t.name: torch.from_numpy(numpy_helper.to_array(t).copy()) for t in proto.graph.initializer}
    for node in proto.graph.node:  # torch writes de-duplicated tensors as Identity outputs
        if node.op_type == "Identity" and node.input[0] in tensors:
            tensors[node.output[0]] = tensors[node.input[0]]
    return tensors


def load_reference(path: str) -> SignatureDenoiser:
    proto = onnx.load(path)
    model = SignatureDenoiser(config_from_metadata(proto))
    state = state_dict_from_initializers(proto)
    model.load_state_dict({k: state[k] for k in model.state_dict()}, strict=True)
    return model.eval()
