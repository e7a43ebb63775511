"""Training of the SiGnature denoiser (tools/train.py); imported with tools/ on sys.path."""
