"""Hydra configs, importable as `fishrl.conf` so installed entry points find them."""
